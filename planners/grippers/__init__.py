"""Gripper models (hardware shared by systems): specs and geometry of the DSG and the SSG."""
