"""scoopcell room: behaviors (see ARCHITECTURE.md)."""
