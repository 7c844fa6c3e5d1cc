"""Decluttering (thesis ch. 5): scenes, the simulated session, the policy, training, evaluation and figures."""
