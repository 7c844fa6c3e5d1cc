"""The Soft ScoopGripper scoop-grasp system (thesis ch. 3): its run, sim bench, trials."""
