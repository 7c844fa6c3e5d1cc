"""Top-down tool poses: the gripper pointing straight down with a given yaw about world z."""

from __future__ import annotations

import math

import numpy as np


def T_world_tcp_down(xyz_m: tuple[float, float, float] | np.ndarray, yaw_rad: float = 0.0) -> np.ndarray:
    """TCP pose at ``xyz_m`` (world, m) with the tool z axis pointing down and its x axis at
    ``yaw_rad`` from world x. The scoops close along the tool x axis."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    T = np.eye(4)
    T[:3, :3] = np.array([[c, s, 0.0], [s, -c, 0.0], [0.0, 0.0, -1.0]])
    T[:3, 3] = np.asarray(xyz_m, dtype=float)
    return T


def tool_yaw(T_world_tcp: np.ndarray) -> float:
    """Yaw (rad) of the tool x axis about world z."""
    return math.atan2(float(T_world_tcp[1, 0]), float(T_world_tcp[0, 0]))


def nearest_equivalent_yaw(yaw_rad: float, reference_rad: float) -> float:
    """Of ``yaw_rad`` and ``yaw_rad ± π`` (the DSG is symmetric), the one nearest ``reference_rad``."""
    best = yaw_rad
    for k in (-2, -1, 0, 1, 2):
        cand = yaw_rad + k * math.pi
        if abs(cand - reference_rad) < abs(best - reference_rad):
            best = cand
    return best
