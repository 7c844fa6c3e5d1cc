"""Limits at the device (defence in depth): an arm whose every motion target is checked against
the cell's safety limits on the arm's own node, whoever sends it — the planner checks them too,
but a call straight to ``dev/arm/rpc/*`` does not pass through the planner."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from scoopcell.devices.errors import MotionRejected
from scoopcell.devices.interfaces import MoveResult
from scoopcell.planners.specs import SafetyLimits


class LimitedArm:
    """``arm`` (any :class:`~scoopcell.devices.interfaces.Arm` backend) behind the cell's
    ``SafetyLimits``: a joint target outside the joint limits, a TCP target (world frame, m) —
    given, or the forward kinematics ``fk`` of a joint target — outside the workspace box, a
    TCP speed above ``max_tcp_speed_m_s`` or a speed scale outside (0, 1] is refused with
    ``MotionRejected`` naming the value and the limit, and nothing moves. Everything else is
    the backend's."""

    def __init__(self, arm: Any, safety: SafetyLimits, fk: Callable[[np.ndarray], np.ndarray]) -> None:
        self._arm = self.inner = arm  # inner: the backend, for what a log names
        self._safety = safety
        self._fk = fk
        self._lo = np.asarray(safety.workspace_min_m, float)
        self._hi = np.asarray(safety.workspace_max_m, float)

    # -- checks ------------------------------------------------------------------------------
    def _check_tcp(self, T_world_tcp: np.ndarray, what: str) -> None:
        T = np.asarray(T_world_tcp, float)
        if T.shape != (4, 4) or not np.isfinite(T).all():
            raise MotionRejected(f"{what}: a TCP pose must be a finite 4x4 matrix")
        p = T[:3, 3]
        if np.any(p < self._lo) or np.any(p > self._hi):
            raise MotionRejected(
                f"{what}: TCP target {np.round(p, 4).tolist()} m is outside the cell's workspace box "
                f"{self._lo.tolist()}..{self._hi.tolist()} m"
            )

    def _check_tcp_speed(self, speed_m_s: float | None, what: str) -> None:
        limit = self._safety.max_tcp_speed_m_s
        if speed_m_s is not None and not 0.0 < speed_m_s <= limit:
            raise MotionRejected(
                f"{what}: TCP speed {speed_m_s} m/s is outside (0, {limit}] m/s, the cell's limit"
            )

    @staticmethod
    def _check_scale(speed_scale: float, what: str) -> None:
        if not 0.0 < speed_scale <= 1.0:
            raise MotionRejected(
                f"{what}: speed_scale {speed_scale} is outside (0, 1] (1: the cell's joint speed limits)"
            )

    def _check_joints(self, q_rad: np.ndarray, what: str) -> None:
        q = np.asarray(q_rad, float)
        lo, hi = np.asarray(self._safety.joint_lower_rad), np.asarray(self._safety.joint_upper_rad)
        if q.shape != lo.shape or not np.isfinite(q).all():
            raise MotionRejected(f"{what}: expected {lo.size} finite joint angles, got {q.tolist()}")
        bad = [i for i in range(q.size) if not lo[i] <= q[i] <= hi[i]]
        if bad:
            i = bad[0]
            raise MotionRejected(
                f"{what}: joint {i} target {q[i]:.4f} rad is outside [{lo[i]:.4f}, {hi[i]:.4f}] rad"
            )

    # -- motions ----------------------------------------------------------------------------
    def move_joints(self, q_rad: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        """The backend's ``move_joints`` once the joints, their TCP and the scale are in limits."""
        self._check_scale(speed_scale, "move_joints")
        self._check_joints(q_rad, "move_joints")
        self._check_tcp(self._fk(np.asarray(q_rad, float)), "move_joints")
        result: MoveResult = self._arm.move_joints(q_rad, speed_scale)
        return result

    def move_to_pose(self, T_world_tcp: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        """The backend's ``move_to_pose`` once the target and the scale are in limits."""
        self._check_scale(speed_scale, "move_to_pose")
        self._check_tcp(T_world_tcp, "move_to_pose")
        result: MoveResult = self._arm.move_to_pose(T_world_tcp, speed_scale)
        return result

    def move_linear(self, T_world_tcp: np.ndarray, speed_m_s: float | None = None) -> MoveResult:
        """The backend's ``move_linear`` once the target and the speed are in limits."""
        self._check_tcp(T_world_tcp, "move_linear")
        self._check_tcp_speed(speed_m_s, "move_linear")
        result: MoveResult = self._arm.move_linear(T_world_tcp, speed_m_s)
        return result

    def guarded_move_linear(
        self, T_world_tcp: np.ndarray, force_threshold_n: float, speed_m_s: float | None = None
    ) -> MoveResult:
        """The backend's ``guarded_move_linear`` once the target and the speed are in limits."""
        self._check_tcp(T_world_tcp, "guarded_move_linear")
        self._check_tcp_speed(speed_m_s, "guarded_move_linear")
        result: MoveResult = self._arm.guarded_move_linear(T_world_tcp, force_threshold_n, speed_m_s)
        return result

    def force_move_linear(
        self,
        T_world_tcp: np.ndarray,
        normal_world: np.ndarray,
        force_n: float,
        speed_m_s: float | None = None,
        stop_force_n: float | None = None,
    ) -> MoveResult:
        """The backend's ``force_move_linear`` once the target and the speed are in limits."""
        self._check_tcp(T_world_tcp, "force_move_linear")
        self._check_tcp_speed(speed_m_s, "force_move_linear")
        result: MoveResult = self._arm.force_move_linear(
            T_world_tcp, normal_world, force_n, speed_m_s, stop_force_n
        )
        return result

    def __getattr__(self, name: str) -> Any:  # joint_state, tcp_pose, stop, wrench, health, …
        return getattr(self._arm, name)
