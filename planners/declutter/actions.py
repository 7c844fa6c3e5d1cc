"""The policy's actions (thesis ch. 5.2.2): a primitive (grasp or push) at a heightmap pixel
with one of 16 orientations (22.5° apart), and their mapping to the world.

Orientation ``i`` is the world yaw ``β = i · 2π/16`` (about +z) of the primitive's direction:
the scoop's heading for the SSG's grasp (from its tip toward the fingers' side), the push's
direction of travel, the closing direction of a parallel jaw. Pixel ``(row, col)`` maps to
world x along columns and y along rows (``WorkspaceSpec``), so a world yaw is the same angle in
(col, row) image coordinates."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np

from scoopcell.planners.declutter.heightmap import Heightmap

N_ROTATIONS = 16
Primitive = Literal["grasp", "push"]
PRIMITIVES: tuple[Primitive, ...] = ("grasp", "push")


def rotation_rad(index: int, n_rotations: int = N_ROTATIONS) -> float:
    """The world yaw (rad) of orientation ``index``."""
    return index * 2.0 * math.pi / n_rotations


def heading(yaw_rad: float) -> np.ndarray:
    """The unit vector of a yaw in the table's plane (world x, y)."""
    return np.array([math.cos(yaw_rad), math.sin(yaw_rad)])


@dataclass(frozen=True)
class PixelAction:
    """One action: ``primitive`` at heightmap pixel ``(row, col)`` with orientation ``rotation``."""

    primitive: Primitive
    rotation: int
    row: int
    col: int

    @property
    def yaw_rad(self) -> float:
        """The action's world yaw β (rad)."""
        return rotation_rad(self.rotation)

    def point_m(self, hm: Heightmap) -> np.ndarray:
        """The 3D location q of the action (world, m): the pixel's centre at its height."""
        return hm.workspace.pixel_to_world(self.row, self.col, float(hm.height_m[self.row, self.col]))


def rotate_image(image: np.ndarray, yaw_rad: float) -> np.ndarray:
    """``image`` (H×W or H×W×C) turned about its centre so that what lay along direction ``yaw``
    from the centre now lies along +col (the content turned by −yaw); out-of-image is 0."""
    h, w = image.shape[:2]
    # cv2's angle is counter-clockwise on screen (rows down), i.e. clockwise in (col, row): −yaw there.
    M = cv2.getRotationMatrix2D(((w - 1) / 2.0, (h - 1) / 2.0), math.degrees(yaw_rad), 1.0)
    return cv2.warpAffine(image, M, (w, h), flags=cv2.INTER_NEAREST, borderValue=0)


def rotated_pixel(row: int, col: int, shape: tuple[int, int], yaw_rad: float) -> tuple[float, float]:
    """Where pixel ``(row, col)`` lands in ``rotate_image(image, yaw_rad)`` (row, col; float)."""
    h, w = shape
    cr, cc = (h - 1) / 2.0, (w - 1) / 2.0
    dr, dc = row - cr, col - cc
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    # turn (dc, dr) by −yaw
    return (cr + (-s * dc + c * dr), cc + (c * dc + s * dr))
