"""Where a slide on the table begins: the scoop's tip set down on the table short of the object
before it slides in, so the scoop meets the object with its wedge, never from above.

A learned approach path (GMR over t, ``planners.primitives.trajectories``) is smooth: its last
few centimetres descend diagonally onto the pre-grasp, where a person's hand had come down in
front of the object and slid in along the table. Followed as it is, the scoop's front lands on
the object's near side or top and pushes it away or presses it into the table."""

from __future__ import annotations

import numpy as np


def heading_xy(T_world_hand: np.ndarray) -> np.ndarray:
    """The hand's horizontal heading (unit, world xy): its x axis (along the scoop to the tip)
    projected on the table."""
    u = np.asarray(T_world_hand, dtype=float)[:2, 0].copy()
    n = float(np.linalg.norm(u))
    if n < 1e-9:
        raise ValueError("the hand's scoop points straight up or down: it has no heading")
    return u / n


def lineup_pose(
    T_world_pregrasp: np.ndarray,
    object_points_world_m: np.ndarray,
    scoop_length_m: float,
    lane_half_width_m: float,
    clear_m: float,
) -> np.ndarray | None:
    """The pre-grasp pose moved straight back along its heading until the scoop's tip is
    ``clear_m`` short of the nearest object point in the scoop's lane (the points within
    ``lane_half_width_m`` of the tip's line; world, m), at the same height and orientation;
    None when the tip at the pre-grasp is already that far short of every such point (or
    nothing is in its lane)."""
    T = np.asarray(T_world_pregrasp, dtype=float)
    u = heading_xy(T)
    v = np.array([-u[1], u[0]])
    tip = T[:3, 3] + T[:3, :3] @ np.array([scoop_length_m / 2, 0.0, 0.0])
    rel = np.asarray(object_points_world_m, dtype=float)[:, :2] - tip[:2]
    lane = np.abs(rel @ v) <= lane_half_width_m
    if not lane.any():
        return None
    back_m = clear_m - float((rel[lane] @ u).min())
    if back_m <= 0.0:
        return None
    out = T.copy()
    out[:2, 3] -= back_m * u
    return out


def along_m(T_world_hand: np.ndarray, T_world_ref: np.ndarray) -> float:
    """How far ``T_world_hand``'s position lies ahead of ``T_world_ref``'s along the latter's
    heading (m, horizontal)."""
    d = np.asarray(T_world_hand, dtype=float)[:2, 3] - np.asarray(T_world_ref, dtype=float)[:2, 3]
    return float(d @ heading_xy(T_world_ref))
