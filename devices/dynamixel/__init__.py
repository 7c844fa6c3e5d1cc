"""Dynamixel (Protocol 2.0) motors with dynamixel-sdk: the register map, the bus, and the
Double-Scoop Gripper driver on two MX-28 motors."""
