"""Moves of the Soft ScoopGripper that every system's grasp ends with: letting the object go
over the drop-off, and backing off with the hand open after a failure."""

from __future__ import annotations

import contextlib

from scipy.spatial.transform import Rotation

from scoopcell.devices.errors import DeviceError, MotionRejected
from scoopcell.devices.interfaces import Arm, ScoopHand


def release_tipping(arm: Arm, hand: ScoopHand, tilt_rad: float) -> None:
    """Open the scoop, straighten the fingers and tip the scoop down by ``tilt_rad`` about the
    hand's y axis so the object slides off (a refused turn leaves it open where it is)."""
    hand.open_scoop()
    hand.extend_fingers()
    T = arm.tcp_pose()
    T[:3, :3] = Rotation.from_rotvec(T[:3, 1] * tilt_rad).as_matrix() @ T[:3, :3]
    with contextlib.suppress(MotionRejected):  # a lost device still faults the cell
        arm.move_to_pose(T, 0.3)


def retreat_open(arm: Arm, hand: ScoopHand, up_m: float = 0.08) -> None:
    """Stop, open the hand and rise ``up_m`` straight up (nowhere to go above: stay, open)."""
    arm.stop()
    hand.open_scoop()
    hand.extend_fingers()
    T = arm.tcp_pose()
    T[2, 3] += up_m
    with contextlib.suppress(DeviceError):
        arm.move_linear(T, 0.1)
