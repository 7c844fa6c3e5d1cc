"""The campaign engine: seeded trials on worker processes or Ray, with progress; a runner per system."""
