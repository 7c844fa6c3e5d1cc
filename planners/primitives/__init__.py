"""The primitives system's planning (thesis ch. 4): object models, pre-grasp primitives and
trajectory models learned from demonstrations."""
