"""Occupancy voxel grids of a point cloud (the input of the thesis's 3D CNNs, ch. 4.2 and
6.2.5): points (m, world frame) binned into n³ cubes of a grid of edge ``edge_m`` centred on a
point, in a frame of the caller's choosing (``R_world_grid``: the grid's axes in the world)."""

from __future__ import annotations

import numpy as np


def voxelise(
    points_m: np.ndarray, centre_m: np.ndarray, R_world_grid: np.ndarray, edge_m: float = 0.3, n: int = 32
) -> np.ndarray:
    """(n, n, n) float32 occupancy: 1 where a point falls, 0 elsewhere; index (i, j, k) along
    the grid's x, y, z. Points outside the grid are dropped."""
    local = (np.asarray(points_m, dtype=float) - np.asarray(centre_m, dtype=float)) @ np.asarray(R_world_grid)
    idx = np.floor((local / edge_m + 0.5) * n).astype(int)
    keep = np.all((idx >= 0) & (idx < n), axis=1)
    grid = np.zeros((n, n, n), dtype=np.float32)
    i, j, k = idx[keep].T
    grid[i, j, k] = 1.0
    return grid


def wall_frame(wall_normal: np.ndarray) -> np.ndarray:
    """A grid frame (columns x, y, z in the world) with z up and x along the wall's horizontal
    normal (from the wall into the room), so the same object–wall pair gives the same grid
    wherever the wall stands."""
    n = np.asarray(wall_normal, dtype=float).copy()
    n[2] = 0.0
    norm = np.linalg.norm(n)
    x = n / norm if norm > 1e-9 else np.array([1.0, 0.0, 0.0])
    z = np.array([0.0, 0.0, 1.0])
    return np.stack([x, np.cross(z, x), z], axis=1)
