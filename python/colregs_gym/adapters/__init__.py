"""The environment in other libraries' shapes: ``sb3`` (a Stable-Baselines3 VecEnv over the native
vector env), ``sb3_multi`` (N worlds x M agents as one SB3 VecEnv), ``pettingzoo`` (every ship an
agent: a PettingZoo ParallelEnv, ``pip install "colregs-gym[multiagent]"``), ``rllib`` (RLlib env
creators and configs, ``[rllib]``). Import the module you need; nothing here is imported eagerly."""
