"""The simulated decluttering cell of thesis ch. 5: the arm with its gripper over a cluttered tabletop."""
