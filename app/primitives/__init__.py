"""The primitives system (thesis ch. 4): demonstrations (synthetic and teleoperated), their dataset, fitting the primitives, the grasp trials."""
