"""Decluttering with a learned heightmap policy (thesis ch. 5): heightmaps, actions, the Q-network and its learning rules."""
