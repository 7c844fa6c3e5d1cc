"""scoopcell room: the PyBullet cell (see ARCHITECTURE.md)."""

from scoopcell.sim_cell.quiet_stdout import c_stdout_to_stderr

with c_stdout_to_stderr():
    import pybullet  # noqa: F401  -- its import prints a banner from C
