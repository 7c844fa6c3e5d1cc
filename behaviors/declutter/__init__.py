"""Decluttering (thesis ch. 5): the grasp and push primitives of each gripper, and the task run under the cell machine."""
