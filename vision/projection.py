"""Camera rays onto planes: where a pixel's ray meets the floor."""

from __future__ import annotations

import numpy as np


def pixel_to_plane(
    pixel: tuple[float, float], K: np.ndarray, T_world_camera: np.ndarray, plane_z_m: float
) -> np.ndarray:
    """Where the camera ray through ``pixel`` meets the horizontal plane z = ``plane_z_m`` (world, m).

    ``T_world_camera`` uses OpenCV camera axes (z forward, x right, y down).
    """
    ray_cam = np.linalg.solve(K, np.array([pixel[0], pixel[1], 1.0]))
    R, o = T_world_camera[:3, :3], T_world_camera[:3, 3]
    ray = R @ ray_cam
    if abs(ray[2]) < 1e-9:
        raise ValueError("the camera ray is parallel to the plane")
    s = (plane_z_m - o[2]) / ray[2]
    if s <= 0:
        raise ValueError("the plane is behind the camera")
    return np.asarray(o + s * ray)
