"""Pure checks of device command arguments, shared by every backend: a bad value is refused
before anything moves, with the value named."""

from __future__ import annotations

import math

import numpy as np

from scoopcell.devices.errors import MotionRejected


def check_opening(opening_m: float) -> float:
    """A scoop opening must be a finite, non-negative distance in metres."""
    if not math.isfinite(opening_m) or opening_m < 0:
        raise MotionRejected(f"opening_m must be a non-negative number, got {opening_m}")
    return opening_m


def check_effort(effort: float) -> float:
    """A closing effort is a fraction of the motors' full torque in (0, 1]."""
    if not 0.0 < effort <= 1.0:
        raise MotionRejected(f"effort must be in (0, 1], got {effort}")
    return effort


def check_force_threshold(force_threshold_n: float) -> float:
    """A guarded move's force threshold must be a positive number of newtons."""
    if not force_threshold_n > 0:
        raise MotionRejected(f"force_threshold_n must be positive, got {force_threshold_n}")
    return force_threshold_n


def check_contact_normal(normal_world: object) -> np.ndarray:
    """A force move's contact normal must be a finite, non-zero 3-vector; returned unit length."""
    n = np.asarray(normal_world, dtype=float)
    if n.shape != (3,) or not np.isfinite(n).all() or np.linalg.norm(n) < 1e-9:
        raise MotionRejected(f"normal_world must be a finite non-zero 3-vector, got {normal_world!r}")
    return np.asarray(n / np.linalg.norm(n))


def check_dovetails(theta_r_rad: float, theta_l_rad: float, limit_rad: float) -> None:
    """Both dovetail angles finite and within ±``limit_rad`` (MotionRejected otherwise)."""
    for name, v in (("theta_r_rad", theta_r_rad), ("theta_l_rad", theta_l_rad)):
        if not math.isfinite(v) or abs(v) > limit_rad + 1e-9:
            raise MotionRejected(f"{name} = {v} is outside ±{limit_rad:.3f} rad")
