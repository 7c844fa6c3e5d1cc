"""Collision checking for the SSG bench: the arm's meshes plus the Soft ScoopGripper's palm
and a box around its extended fingers, against the table, the wall and the drop-off box.

The scoop plate itself is left out on purpose: the scoop grasp slides it on the table or a
wall (a contact move, bounded by force, not by geometry)."""

from __future__ import annotations

from collections.abc import Callable

import coal
import numpy as np

from planners.collision import CollisionChecker
from planners.grippers.ssg import PALM_DEPTH_M, SoftScoopGripperSpec


class SsgCollisionChecker(CollisionChecker):
    """``CollisionChecker`` with the SSG's palm and finger envelope on the flange."""

    gripper_prefix = "ssg_"

    def _attach_gripper(  # type: ignore[override]
        self, attach: Callable[[str, coal.CollisionGeometry, np.ndarray], int], g: SoftScoopGripperSpec
    ) -> None:
        T_fh = g.T_flange_hand()
        L, W = g.scoop_length_m, g.scoop_width_m
        hb = g.palm_block_height_m
        T = np.eye(4)
        T[:3, 3] = (-L / 2 - PALM_DEPTH_M / 2, 0.0, hb / 2 + 0.01)  # the palm, 1 cm above the scoop
        attach("ssg_palm", coal.Box(PALM_DEPTH_M, W + 0.02, hb - 0.02), T_fh @ T)
        finger = sum(g.phalanx_lengths_m)
        T = np.eye(4)
        T[:3, 3] = (-L / 2 + finger / 2, 0.0, g.finger_axis_height_m)
        attach(
            "ssg_fingers",
            coal.Box(finger, 2 * g.finger_offset_m + g.finger_width_m, g.finger_width_m),
            T_fh @ T,
        )

    def set_finger_angle(self, open_rad: float) -> None:
        """The SSG's envelope does not depend on an opening."""
