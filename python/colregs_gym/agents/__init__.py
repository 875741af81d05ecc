"""Agents that act in the env: ``models`` (a saved SB3 model with its observation statistics and env
config, ensembles of them; loading needs ``pip install "colregs-gym[train]"``), ``shield`` (a safety
filter that hands control to a baseline while a collision is imminent), ``demonstrations`` (a
baseline's demonstrations in the env's action space, for behaviour cloning and DAgger)."""
