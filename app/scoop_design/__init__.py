"""The scoop-design system (thesis ch. 6) at the composition root: the design of scoops for a
hand over object–wall pairs, and the scoop-selection CNN's dataset, training and checkpoint."""

HANDS: tuple[str, ...] = ("ssg", "softhand")  # the hands scoops are designed for
