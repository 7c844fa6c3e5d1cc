"""The scoop-design system (thesis ch. 6) at the composition root: the design of scoops for a hand over object–wall pairs."""
