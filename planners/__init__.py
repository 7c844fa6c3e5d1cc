"""scoopcell room: planners (see ARCHITECTURE.md)."""
