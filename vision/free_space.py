"""The space a depth camera saw through: a point lies in free space when the camera's ray to
it went on to a surface farther away. The hull of an object's points fills a bowl's cavity
and the wedge under an overhang; what the camera saw through is not there."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.ndimage import minimum_filter


@dataclass(frozen=True)
class DepthView:
    """One depth image (m along the optical axis, 0 where nothing was measured), its 3x3
    camera matrix ``K`` and the camera's pose ``T_world_camera`` (OpenCV axes: z forward)."""

    depth_m: np.ndarray
    K: np.ndarray
    T_world_camera: np.ndarray

    def __post_init__(self) -> None:
        d = np.asarray(self.depth_m, dtype=float)
        # The nearest surface within a pixel either way: a point beside a silhouette's edge is
        # judged against the nearer side; a pixel next to one with no return is unknown.
        object.__setattr__(self, "_near_m", minimum_filter(np.where(d > 0.0, d, 0.0), size=3, mode="nearest"))
        object.__setattr__(self, "_T_camera_world", np.linalg.inv(self.T_world_camera))

    def clearance_m(self, points_world: np.ndarray) -> np.ndarray:
        """How far (m, along the optical axis) each point (…, 3, world) lies in front of the
        surface the camera saw along its ray: > 0 in free space, < 0 behind the surface (hidden,
        perhaps solid). NaN where unknown: outside the image, behind the camera, or a pixel
        without depth."""
        p = np.asarray(points_world, dtype=float)
        T_cw: np.ndarray = self._T_camera_world  # type: ignore[attr-defined]
        pc = p @ T_cw[:3, :3].T + T_cw[:3, 3]
        z = pc[..., 2]
        with np.errstate(divide="ignore", invalid="ignore"):
            u = np.rint(self.K[0, 0] * pc[..., 0] / z + self.K[0, 2])
            v = np.rint(self.K[1, 1] * pc[..., 1] / z + self.K[1, 2])
        near: np.ndarray = self._near_m  # type: ignore[attr-defined]
        h, w = near.shape
        ok = (z > 0.0) & (u >= 0) & (u < w) & (v >= 0) & (v < h)
        seen = np.full(z.shape, np.nan)
        seen[ok] = near[v[ok].astype(int), u[ok].astype(int)]
        seen[seen <= 0.0] = np.nan
        return np.asarray(seen - z)
