"""Depth images to point clouds (pinhole back-projection), in the camera or the world frame."""

from __future__ import annotations

import numpy as np


def depth_to_points(
    depth_m: np.ndarray, K: np.ndarray, T_world_camera: np.ndarray | None = None, max_depth_m: float = 2.5
) -> np.ndarray:
    """Back-project every pixel with 0 < depth < ``max_depth_m`` (m, along the optical axis)
    through the 3x3 camera matrix ``K``; (N, 3) points in the camera frame (OpenCV axes), or
    in the world frame when ``T_world_camera`` is given."""
    h, w = depth_m.shape
    v, u = np.mgrid[0:h, 0:w]
    z = depth_m.astype(float)
    ok = (z > 0.0) & (z < max_depth_m)
    x = (u[ok] - K[0, 2]) * z[ok] / K[0, 0]
    y = (v[ok] - K[1, 2]) * z[ok] / K[1, 1]
    pts = np.stack([x, y, z[ok]], 1)
    if T_world_camera is not None:
        pts = pts @ T_world_camera[:3, :3].T + T_world_camera[:3, 3]
    return pts


def crop_box(points: np.ndarray, lo_m: np.ndarray, hi_m: np.ndarray) -> np.ndarray:
    """The points inside the axis-aligned box [lo, hi] (m)."""
    lo, hi = np.asarray(lo_m), np.asarray(hi_m)
    return np.asarray(points[np.all((points >= lo) & (points <= hi), axis=1)])
