"""The scoop-grasp system (thesis ch. 3): its machine as data and executor."""
