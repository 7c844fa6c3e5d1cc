"""scoopcell room: app (see ARCHITECTURE.md)."""
