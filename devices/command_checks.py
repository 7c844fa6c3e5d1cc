"""Pure checks of device command arguments, shared by every backend: a bad value is refused
before anything moves, with the value named."""

from __future__ import annotations

import math

from devices.errors import MotionRejected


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
