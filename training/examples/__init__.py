"""Examples of other RL libraries on colregs-gym (CleanRL, RLlib)."""
