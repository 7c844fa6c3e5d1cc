"""The scoop-design system's simulated benches: the Pisa/IIT SoftHand on an arm (thesis ch. 6)."""
