"""Colour and depth heightmaps of the workspace from a fixed RGB-D camera (thesis ch. 5.2.1,
after Zeng et al.'s VPG): the depth image back-projected to a world point cloud, the points
inside the workspace binned into square pixels, each pixel keeping its highest point.

Pixel ``(row, col)`` covers world x in ``[x0 + col·res, x0 + (col+1)·res)`` and y in
``[y0 + row·res, y0 + (row+1)·res)``; heights are metres above the table (z = 0)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from scoopcell.planners.specs import PositiveFloat, StrictModel


class WorkspaceSpec(StrictModel):
    """The square tabletop the policy acts on: its centre (world, m), side (m) and pixels per side."""

    centre_xy_m: tuple[float, float] = (0.55, 0.0)
    size_m: PositiveFloat = 0.3
    pixels: int = 100
    max_height_m: PositiveFloat = 0.3  # points above this are not the scene (the arm, the hand)

    @property
    def resolution_m(self) -> float:
        """The side of one pixel (m)."""
        return self.size_m / self.pixels

    @property
    def origin_xy_m(self) -> tuple[float, float]:
        """World x, y of the corner of pixel (0, 0)."""
        h = self.size_m / 2
        return (self.centre_xy_m[0] - h, self.centre_xy_m[1] - h)

    def pixel_to_world(self, row: int, col: int, height_m: float = 0.0) -> np.ndarray:
        """World point (m) at the centre of pixel ``(row, col)``, ``height_m`` above the table."""
        x0, y0 = self.origin_xy_m
        r = self.resolution_m
        return np.array([x0 + (col + 0.5) * r, y0 + (row + 0.5) * r, height_m])

    def world_to_pixel(self, xy_m: np.ndarray) -> tuple[int, int]:
        """The pixel ``(row, col)`` holding world point ``xy_m``; ValueError outside the workspace."""
        x0, y0 = self.origin_xy_m
        col = int(np.floor((float(xy_m[0]) - x0) / self.resolution_m))
        row = int(np.floor((float(xy_m[1]) - y0) / self.resolution_m))
        if not (0 <= row < self.pixels and 0 <= col < self.pixels):
            raise ValueError(f"point {np.round(xy_m[:2], 4).tolist()} m is outside the workspace")
        return row, col


@dataclass(frozen=True)
class Heightmap:
    """One state of the scene: colour (uint8 H×W×3, RGB) and height above the table (float32
    H×W, m; 0 where the table or nothing was seen) over ``workspace``."""

    color: np.ndarray
    height_m: np.ndarray
    workspace: WorkspaceSpec

    def occupied(self, threshold_m: float = 0.01) -> np.ndarray:
        """Pixels higher than ``threshold_m`` above the table (bool H×W)."""
        return self.height_m > threshold_m

    def looks_clear(self, min_pixels: int = 20) -> bool:
        """Whether the camera sees the table clear: fewer ``occupied`` pixels than a 2 cm object
        shows (what is left, if anything, lies beyond the heightmap's edge)."""
        return int(self.occupied().sum()) < min_pixels


def points_from_depth(
    depth_m: np.ndarray, K: np.ndarray, T_world_camera: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """World points (N×3, m) of the measured pixels of a depth image (OpenCV camera axes) and
    the flat indices of those pixels."""
    h, w = depth_m.shape
    v, u = np.indices((h, w))
    z = depth_m.reshape(-1).astype(float)
    valid = np.flatnonzero(z > 0)
    z = z[valid]
    x = (u.reshape(-1)[valid] - K[0, 2]) * z / K[0, 0]
    y = (v.reshape(-1)[valid] - K[1, 2]) * z / K[1, 1]
    pts_cam = np.stack([x, y, z], 1)
    pts = pts_cam @ T_world_camera[:3, :3].T + T_world_camera[:3, 3]
    return pts, valid


def heightmap_from_rgbd(
    image_rgb: np.ndarray,
    depth_m: np.ndarray,
    K: np.ndarray,
    T_world_camera: np.ndarray,
    workspace: WorkspaceSpec,
) -> Heightmap:
    """The colour and depth heightmaps of one registered RGB-D frame: points binned into the
    workspace's pixels, each pixel keeping its highest point (sorted by height, the last write
    wins) and that point's colour."""
    pts, idx = points_from_depth(depth_m, K, T_world_camera)
    colors = image_rgb.reshape(-1, 3)[idx]
    x0, y0 = workspace.origin_xy_m
    res, n = workspace.resolution_m, workspace.pixels
    col = np.floor((pts[:, 0] - x0) / res).astype(int)
    row = np.floor((pts[:, 1] - y0) / res).astype(int)
    keep = (col >= 0) & (col < n) & (row >= 0) & (row < n) & (pts[:, 2] < workspace.max_height_m)
    pts, colors, row, col = pts[keep], colors[keep], row[keep], col[keep]
    order = np.argsort(pts[:, 2])
    height = np.zeros((n, n), np.float32)
    color = np.zeros((n, n, 3), np.uint8)
    height[row[order], col[order]] = np.clip(pts[order, 2], 0.0, None)
    color[row[order], col[order]] = colors[order]
    return Heightmap(color, height, workspace)


def heightmap_changed(
    before: Heightmap, after: Heightmap, threshold_m: float = 0.01, min_pixels: int = 300
) -> bool:
    """Whether the scene changed between two heightmaps (the push reward's test, as VPG's):
    at least ``min_pixels`` pixels moved by more than ``threshold_m``."""
    diff = np.abs(after.height_m - before.height_m) > threshold_m
    return int(diff.sum()) >= min_pixels
