"""Processes and services shared by every system: device nodes, device watch, the cell service."""
