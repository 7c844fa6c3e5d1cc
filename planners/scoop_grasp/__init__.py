"""The scoop-grasp system's planning (thesis ch. 3): the GA's model, poses, objects, bench."""
