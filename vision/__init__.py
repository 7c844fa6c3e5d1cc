"""scoopcell room: vision (see ARCHITECTURE.md)."""
