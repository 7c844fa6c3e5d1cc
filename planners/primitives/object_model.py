"""The object as the primitives of thesis ch. 4 see it: the object frame {O} from a point cloud
(z up, perpendicular to the table; y along the longest horizontal side; x = y × z; origin at
the centre of the bounding box's base) and the object properties d of the two models:

- bounding box: d = [l, w, h], the box's sizes along O's x, y, z (m; w ≥ l);
- shape (sphere, cylinder, hollow, cuboid): sphere d = [h]; cylinder and hollow d = [w, h]
  (the longest horizontal size — a standing cylinder's diameter, a lying one's length — and
  the height); cuboid d = [l, w, h].

The sign of y (and with it x) is not fixed by the box: it is chosen so that x points away
from a reference point (the arm's base), so one scene gives one frame. Nor is y fixed where
the footprint has no longest side: a round one's x points straight away from the reference
(``ROUND_RATIO``, ``ROUND_FILL``), a square's x is the side's direction nearest to that
(``SQUARE_RATIO``) (the rectangle OpenCV fits round a disc lies at any angle, and a grasp
demonstrated beside a can at one angle would be learned at another)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import cv2
import numpy as np

Shape = Literal["sphere", "cylinder", "hollow", "cuboid"]
SHAPES: tuple[Shape, ...] = ("sphere", "cylinder", "hollow", "cuboid")
ROUND_RATIO = (
    0.75  # a round footprint's (a disc's, seen from one side) short side at least this × its long side
)
ROUND_FILL = 0.88  # ... and it fills less of its rectangle than this (a disc or a half disc: π/4)
SQUARE_RATIO = 0.92  # a square footprint's short side at least this × its long side


@dataclass(frozen=True)
class ObjectFrame:
    """T_world_object (4×4, m) and the bounding box's sizes [l, w, h] along O's axes (m)."""

    T_world_object: np.ndarray
    lwh_m: np.ndarray


def object_frame(points_world_m: np.ndarray, reference_xy_m: tuple[float, float] = (0.0, 0.0)) -> ObjectFrame:
    """The frame {O} and bounding box of an object's points (world frame, table at z = 0 or the
    points' lowest height): the minimum-area rectangle of the points' footprint (OpenCV), its
    longest side as y. ``reference_xy_m`` (the arm's base) fixes the sign: x points away; for a
    footprint with no longest side, x is the square's side nearest to pointing away, or a round
    one's direction away (module doc), and l, w its shorter and longer side."""
    P = np.asarray(points_world_m, dtype=float)
    if len(P) < 5:
        raise ValueError(f"an object frame needs at least 5 points, got {len(P)}")
    xy = P[:, :2].astype(np.float32)
    (cx, cy), (sa, sb), angle_deg = cv2.minAreaRect(xy)
    a = np.radians(angle_deg)
    side_a = np.array([np.cos(a), np.sin(a)])  # the rectangle's side of length sa
    w, length = max(sa, sb), min(sa, sb)
    away = np.array([cx, cy]) - np.asarray(reference_xy_m, dtype=float)
    x_sym = _symmetric_x(xy, length, w, side_a, away)
    if x_sym is not None:
        x2, y2 = x_sym, np.array([-x_sym[1], x_sym[0]])
    else:
        y2 = side_a if sa >= sb else np.array([-side_a[1], side_a[0]])
        x2 = np.array([y2[1], -y2[0]])  # x = y × z in the plane
        if x2 @ away < 0:
            x2, y2 = -x2, -y2
    z0, z1 = float(min(P[:, 2].min(), 0.0)), float(P[:, 2].max())
    T = np.eye(4)
    T[:3, 0] = (x2[0], x2[1], 0.0)
    T[:3, 1] = (y2[0], y2[1], 0.0)
    T[:3, 2] = (0.0, 0.0, 1.0)
    T[:3, 3] = (cx, cy, z0)
    return ObjectFrame(T, np.array([length, w, z1 - z0]))


def _symmetric_x(
    xy: np.ndarray, length_m: float, w_m: float, side_a: np.ndarray, away: np.ndarray
) -> np.ndarray | None:
    """O's x for a footprint with no longest side (module doc): the unit ``away`` for a round
    one, the rectangle's side direction nearest to it for a square; None for any other
    footprint (or an object at the reference itself)."""
    norm = float(np.linalg.norm(away))
    if w_m <= 0.0 or norm < 1e-9 or length_m < ROUND_RATIO * w_m:
        return None
    fill = float(cv2.contourArea(cv2.convexHull(xy))) / (length_m * w_m)
    if fill < ROUND_FILL:
        return np.asarray(away / norm, dtype=float)
    if length_m < SQUARE_RATIO * w_m:
        return None
    sides = [side_a, -side_a, np.array([-side_a[1], side_a[0]]), np.array([side_a[1], -side_a[0]])]
    return max(sides, key=lambda d: float(d @ away))


def shape_properties(shape: Shape, lwh_m: np.ndarray) -> np.ndarray:
    """The shape model's d for a bounding box [l, w, h] (m): see the module doc."""
    length, w, h = (float(v) for v in lwh_m)
    if shape == "sphere":
        return np.array([h])
    if shape in ("cylinder", "hollow"):
        return np.array([w, h])
    return np.array([length, w, h])
