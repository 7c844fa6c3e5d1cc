"""The parallel-jaw baseline's primitives, as Zeng et al.'s VPG defines them, over the Arm and
Gripper interfaces.

Grasp: the jaws open, closing along β, top-down at the action's point, 4.5 cm below the surface
seen there (at least 1.2 cm above the table); close; lift. The hand's verdict: the jaws stopped
apart (the gap above ``min_gap_m``), as VPG reads its gripper's joint.

Push: the jaws closed, the fingertips at the action's point 1.5 cm above the table (the
descent stops on contact), a straight move of 10 cm along β, then up."""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.behaviors.declutter.primitives import ActionOutcome
from scoopcell.devices.errors import MotionRejected
from scoopcell.devices.interfaces import Arm, Gripper
from scoopcell.planners.declutter.actions import PixelAction
from scoopcell.planners.declutter.heightmap import Heightmap
from scoopcell.planners.grippers.parallel_jaw import ParallelJawSpec


@dataclass(frozen=True)
class ParallelJawDeclutterSettings:
    """Motion and verdict parameters (m, m/s, N). ``bin_pose`` is T_world_tcp over the bin."""

    home_q_rad: tuple[float, ...]
    bin_pose: np.ndarray
    approach_m: float = 0.10
    grasp_depth_m: float = 0.045
    min_tcp_height_m: float = 0.012
    descent_speed_m_s: float = 0.05
    contact_force_n: float = 10.0
    lift_m: float = 0.15
    lift_speed_m_s: float = 0.25
    min_gap_m: float = 0.005
    push_length_m: float = 0.10
    push_speed_m_s: float = 0.1


def top_down(point_m: np.ndarray, yaw_rad: float) -> np.ndarray:
    """T_world_tcp pointing straight down at ``point_m`` with the jaws closing along ``yaw_rad``."""
    T = np.eye(4)
    # tool z down; tool y (the closing direction) along the yaw
    T[:3, :3] = (
        Rotation.from_euler("z", yaw_rad - math.pi / 2).as_matrix()
        @ Rotation.from_euler("y", math.pi).as_matrix()
    )
    T[:3, 3] = point_m
    return T


class ParallelJawDeclutterPrimitives:
    """Grasp and push with the parallel jaw (see the module doc)."""

    def __init__(
        self, arm: Arm, gripper: Gripper, spec: ParallelJawSpec, settings: ParallelJawDeclutterSettings
    ) -> None:
        self.arm, self.gripper, self.spec, self.s = arm, gripper, spec, settings

    def tcp_m(self) -> np.ndarray:
        """The TCP's position (world, m)."""
        return np.asarray(self.arm.tcp_pose()[:3, 3])

    def home(self) -> None:
        """Back to the home joints (out of the camera's view)."""
        self.arm.move_joints(np.asarray(self.s.home_q_rad))

    def _grasp_pose(self, action: PixelAction, hm: Heightmap) -> np.ndarray:
        p = action.point_m(hm)
        p[2] = max(p[2] - self.s.grasp_depth_m, self.s.min_tcp_height_m)
        return top_down(p, action.yaw_rad)

    def _push_pose(self, action: PixelAction, hm: Heightmap) -> np.ndarray:
        p = action.point_m(hm)
        p[2] = self.s.min_tcp_height_m
        return top_down(p, action.yaw_rad)

    def approach_pose(self, action: PixelAction, hm: Heightmap) -> np.ndarray:
        """T_world_tcp the arm first goes to (a joint move from home) to run ``action``:
        ``approach_m`` above the grasp's or the push's start."""
        T = self._grasp_pose(action, hm) if action.primitive == "grasp" else self._push_pose(action, hm)
        T[2, 3] += self.s.approach_m
        return T

    def _descend(self, T: np.ndarray) -> None:
        above = T.copy()
        above[2, 3] += self.s.approach_m
        self.arm.move_to_pose(above)
        self.arm.guarded_move_linear(T, self.s.contact_force_n, self.s.descent_speed_m_s)

    def _up(self) -> None:
        up = self.arm.tcp_pose()
        up[2, 3] += self.s.lift_m
        with contextlib.suppress(MotionRejected):
            self.arm.move_linear(up, self.s.lift_speed_m_s)

    def grasp(self, action: PixelAction, hm: Heightmap) -> ActionOutcome:
        """The grasp at ``action`` (see the module doc); ends lifted."""
        self.gripper.open(self.spec.max_opening_m)
        try:
            self._descend(self._grasp_pose(action, hm))
        except MotionRejected as e:
            return ActionOutcome("grasp", False, reason=f"approach refused: {e}")
        self.gripper.close(1.0)
        self._up()
        st = self.gripper.state()
        held = st.opening_m > self.s.min_gap_m
        return ActionOutcome(
            "grasp", True, motor_success=held, details={"gap_m": st.opening_m, "load": max(st.motor_load)}
        )

    def push(self, action: PixelAction, hm: Heightmap) -> ActionOutcome:
        """The push from ``action``'s point along β (see the module doc)."""
        self.gripper.close(1.0)
        try:
            self._descend(self._push_pose(action, hm))
            end = self.arm.tcp_pose()
            end[:2, 3] += self.s.push_length_m * np.array(
                [math.cos(action.yaw_rad), math.sin(action.yaw_rad)]
            )
            self.arm.move_linear(end, self.s.push_speed_m_s)
        except MotionRejected as e:
            self._up()
            return ActionOutcome("push", False, reason=f"push refused: {e}")
        self._up()
        return ActionOutcome("push", True)

    def release(self, over_bin: bool) -> None:
        """Open the jaws over the bin or here."""
        if over_bin:
            with contextlib.suppress(MotionRejected):
                self.arm.move_to_pose(self.s.bin_pose)
        self.gripper.open(self.spec.max_opening_m)
