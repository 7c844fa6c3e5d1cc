"""The topology system's pure computation (thesis ch. 7): the finite-element grid, SIMP, the
analysis of the scoop's force maps."""
