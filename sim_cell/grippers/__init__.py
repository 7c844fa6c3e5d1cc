"""Simulated grippers: generated URDF models and their device backends (DSG, SSG)."""
