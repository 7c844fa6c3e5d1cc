"""The primitives system (thesis ch. 4): the grasp with learned primitives, under the cell machine."""
