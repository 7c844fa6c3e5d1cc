"""A pre-grasp as the primitives of thesis ch. 4 encode it: the hand frame H (the SSG's TCP,
``planners.grippers.ssg``: x along the scoop to its tip, z from the scoop toward the fingers)
in the object frame {O}, and the fingers' dovetail angles.

The vector p = [h_x, h_y, h_z, φ, θ, ψ, γ_r, γ_l]: position h (m, in O); orientation
R_object_hand = Rz(φ)·Ry(ψ)·Rx(θ) — φ the direction of approach (yaw about O's z), ψ the
scoop's inclination (pitch, positive tips the scoop's tip down), θ the hand's roll about the
scoop's axis (rad); γ the right and left dovetails (rad). The three strategies the thesis
named after looking at its clusters are told apart by the same angles: C rolls the hand
(|θ| > 45°: the scoop on the object's side), A inclines the scoop steeply (ψ > 25°: the
object reached from its upper part), B keeps it nearly flat (the scoop under the object)."""

from __future__ import annotations

import math
from typing import Literal

import numpy as np
from scipy.spatial.transform import Rotation

Strategy = Literal["A", "B", "C"]
POSE_DIM = 8
ORIENTATION_COLUMNS = (3, 4, 5)
HEIGHT_COLUMN = 2
ROLL_FOR_SIDE_RAD = math.radians(45.0)
PITCH_FOR_TOP_RAD = math.radians(25.0)


def pose_vector(T_object_hand: np.ndarray, dovetails_rad: tuple[float, float]) -> np.ndarray:
    """p (8,) of a hand pose in O and its dovetail angles (see the module doc)."""
    yaw, pitch, roll = Rotation.from_matrix(np.asarray(T_object_hand)[:3, :3]).as_euler("ZYX")
    h = np.asarray(T_object_hand)[:3, 3]
    return np.array([h[0], h[1], h[2], yaw, roll, pitch, dovetails_rad[0], dovetails_rad[1]], dtype=float)


def hand_pose(p: np.ndarray) -> tuple[np.ndarray, tuple[float, float]]:
    """T_object_hand (4×4) and the dovetail angles of a pre-grasp vector p."""
    p = np.asarray(p, dtype=float)
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("ZYX", [p[3], p[5], p[4]]).as_matrix()
    T[:3, 3] = p[:3]
    return T, (float(p[6]), float(p[7]))


def strategy_of(p: np.ndarray) -> Strategy:
    """The strategy a pre-grasp belongs to, from its roll and inclination (module doc)."""
    roll, pitch = float(p[4]), float(p[5])
    if abs(roll) > ROLL_FOR_SIDE_RAD:
        return "C"
    return "A" if pitch > PITCH_FOR_TOP_RAD else "B"
