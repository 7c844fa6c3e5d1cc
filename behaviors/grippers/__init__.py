"""Behaviours of the grippers several systems use (the SSG's release and retreat)."""
