"""KUKA LBR iiwa through a Sunrise application speaking scoopcell's line protocol over TCP."""
