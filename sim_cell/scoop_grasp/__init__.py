"""The simulated SSG bench (thesis ch. 3): its world and composition."""
