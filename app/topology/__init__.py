"""The topology system's commands (thesis ch. 7): force campaign → analysis → SIMP → STL."""
