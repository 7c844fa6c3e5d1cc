"""Learning shared by the systems (the voxel CNN of thesis ch. 4 and 6)."""
