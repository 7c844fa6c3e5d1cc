"""The scoop-design system (thesis ch. 6): scoops as design variables, the top grasp with a scoop beside a wall, the optimisation and the clustering."""
