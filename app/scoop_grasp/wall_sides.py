"""The orientations in which an object stands against the bench's wall with a side on it, as
the thesis placed its Experiment 2 objects ("one side touching the wall and one touching the
table", a few trials per distinct orientation, ch. 3.3.2): on each face it may rest on, each
distinct side of its footprint on the wall.

Frames: yaws (rad) about the world's z, turning the object from a resting pose (its own in
the objects file, or one of ``planners.resting_poses``); the wall's face looks toward −x
(``SsgCellFile.wall_face_x_m``), so a side lies on it when its outward normal points along +x.
"""

from __future__ import annotations

import math

import cv2
import numpy as np

from scoopcell.planners.objects import GraspObject
from scoopcell.planners.resting_poses import resting_poses, turned_object


def side_on_wall_yaws(obj: GraspObject, same_within_m: float = 0.002) -> tuple[float, ...]:
    """The distinct yaws that lay a side of ``obj``'s footprint flat on the wall: each side of
    the footprint's minimum-area rectangle (OpenCV) turned to face +x. Yaws that put the same
    footprint against the wall (a box's opposite sides, all four of a disc's) count once: the
    footprint's depth from the wall and its width along it, to ``same_within_m``."""
    foot = np.asarray(obj.mesh.convex_hull.vertices - obj.com_m)[:, :2]
    (_, _), (_, _), angle_deg = cv2.minAreaRect(foot.astype(np.float32))
    yaws: list[float] = []
    seen: list[np.ndarray] = []
    for k in range(4):
        normal_rad = math.radians(angle_deg) + k * math.pi / 2  # a side's outward normal
        yaw = math.remainder(-normal_rad, 2 * math.pi)
        c, s = math.cos(yaw), math.sin(yaw)
        turned = foot @ np.array([[c, s], [-s, c]])
        extent = turned.max(axis=0) - turned.min(axis=0)  # (depth from the wall, width along it)
        if any(np.all(np.abs(extent - e) <= same_within_m) for e in seen):
            continue
        seen.append(extent)
        yaws.append(yaw)
    return tuple(yaws)


def wall_orientations(obj: GraspObject) -> tuple[tuple[np.ndarray, float], ...]:
    """Every distinct way ``obj`` stands with a side on the wall: (R, yaw) — each resting pose
    (``resting_poses``: its own first; a box on each of its three faces) turned by R (3x3,
    object frame), then each of that pose's ``side_on_wall_yaws``. The thesis's counts for
    its Table 3.3 objects: a box 6, a lying bar 2, a standing can 3 (standing; lying along
    the wall or end-on), a ball 1."""
    return tuple((R, yaw) for R in resting_poses(obj) for yaw in side_on_wall_yaws(turned_object(obj, R)))
