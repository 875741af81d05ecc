"""Training and evaluation scripts for colregs-gym agents, and their helpers (``configs``, ``stats``),
importable by name from the repository root (``from training.stats import iqm_ci``)."""
