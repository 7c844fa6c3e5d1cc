"""The scoop-design system's behaviours: the SoftHand's top grasp beside a wall (thesis ch. 6.3.3)."""
