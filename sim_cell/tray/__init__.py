"""The simulated tray cell (thesis ch. 8): its world, food, scenes and physics judges."""
