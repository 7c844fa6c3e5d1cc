"""scoopcell room: sim_cell (see ARCHITECTURE.md)."""
