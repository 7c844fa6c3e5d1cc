"""Sim backends of the device interfaces every simulated cell shares: the arm, the palm camera
and the wrist force/torque sensor.
"""

from __future__ import annotations

import contextlib
import functools
import threading
from collections.abc import Callable
from typing import Any

import numpy as np
import pybullet
from scipy.spatial.transform import Rotation

from scoopcell.devices.command_checks import check_contact_normal, check_force_threshold
from scoopcell.devices.errors import MotionRejected
from scoopcell.devices.interfaces import CameraIntrinsics, Frame, JointState, MoveResult, MoveStatus, Wrench
from scoopcell.planners.collision import CollisionChecker, CollisionError
from scoopcell.planners.kinematics import ArmKinematics, UnreachableError
from scoopcell.planners.specs import CameraSpec, SafetyLimits
from scoopcell.planners.trajectory import (
    JointTrajectory,
    LimitViolation,
    MotionLimits,
    plan_joint_move,
    plan_linear_move,
)
from scoopcell.sim_cell.physics_world import PhysicsWorld, pinhole_projection


class SimForceTorque:
    """The wrist F/T sensor: the reaction wrench in the gripper's flange joint, tared by ``zero``.

    Reports the force the environment applies to the gripper in the flange frame, low-pass
    filtered with a first-order filter of ``filter_time_constant_s`` (like a sensor's own filter).
    """

    def __init__(self, world: PhysicsWorld, filter_time_constant_s: float = 0.004) -> None:
        self.world = world
        self._tare = np.zeros(6)
        self._filtered = np.zeros(6)
        self.streaming = False  # sampled every control period while True (a guarded move)
        period = world.control_period_s
        self._alpha = min(1.0, period / filter_time_constant_s)
        world.add_step_hook(self._sample, period_s=period)

    def _raw(self) -> np.ndarray:
        # PyBullet gives the force the child link (gripper) exerts through the joint, in the
        # joint frame (= flange frame); the environment's push on the gripper is its negative
        # once the gripper's own weight is tared away.
        return -np.asarray(
            self.world.bc.getJointState(self.world.robot, self.world.idx.flange_joint)[2], dtype=float
        )

    def _sample(self) -> None:
        if self.streaming:
            self._filtered += self._alpha * (self._raw() - self._filtered)

    def zero(self) -> None:
        """Tare: the current reading becomes zero."""
        with self.world.lock:
            self._filtered = self._raw()
        self._tare = self._filtered.copy()

    def wrench(self) -> Wrench:
        """The tared wrench on the gripper in the flange frame (filtered while streaming)."""
        with self.world.lock:
            if not self.streaming:
                self._filtered = self._raw()
            w = self._filtered - self._tare
        return Wrench(force_n=w[:3].copy(), torque_nm=w[3:].copy(), stamp_s=self.world.time_s)


def _counted_call(method: Callable[..., MoveResult]) -> Callable[..., MoveResult]:
    """A SimArm motion method that counts itself in ``busy`` while it plans and runs."""

    @functools.wraps(method)
    def call(self: SimArm, *args: Any, **kwargs: Any) -> MoveResult:
        with self._stops_lock:
            self._calls += 1
        try:
            return method(self, *args, **kwargs)
        finally:
            with self._stops_lock:
                self._calls -= 1

    return call


class SimArm:
    """The simulated arm: plans each motion, checks it against limits and obstacles, then
    streams it to the joints, stepping the world until it ends."""

    def __init__(
        self,
        world: PhysicsWorld,
        kinematics: ArmKinematics,
        collision: CollisionChecker,
        safety: SafetyLimits,
        ft: SimForceTorque,
        settle_tolerance_rad: float = 2e-3,
        before_planning: Callable[[], None] | None = None,
    ) -> None:
        """``before_planning`` runs before each motion is planned: it updates the collision
        checker's gripper envelope for the gripper's present opening."""
        self.world = world
        self._before_planning = before_planning or (lambda: None)
        self.kin = kinematics
        self.collision = collision
        self.safety = safety
        self.limits = MotionLimits.from_safety(safety)
        self.ft = ft
        self._joints = list(world.idx.arm_joints)
        self._set_motors = world.bc.setJointMotorControlArray  # bound once (hot path)
        self._get_states = world.bc.getJointStates
        self._forces = list(world.idx.arm_max_force_nm)
        self._traj: JointTrajectory | None = None
        self._t0 = 0.0
        self._hold = self.joint_state().q_rad
        self._hold_sent = False
        self._stops = 0  # how many stops came so far (a motion ends when it changes)
        self._calls = 0  # motion calls in progress (planning or streaming)
        self._stops_lock = threading.Lock()
        self._force_moving = False
        self._period_s = world.control_period_s
        self._settle_tol = settle_tolerance_rad
        self._blocked_tol = 0.02
        world.add_step_hook(self._control, period_s=world.control_period_s)

    # -- streaming ----------------------------------------------------------------------
    def _control(self) -> None:
        if self._traj is not None:
            # Command the state one control period ahead: the joint servos track toward it.
            s = self._traj.sample(self.world.time_s - self._t0 + self._period_s)
            q, qd = s.q_rad, s.qd_rad_s
            self._hold_sent = False
        elif self._hold_sent:
            return  # the servos keep their last hold target
        else:
            q, qd = self._hold, np.zeros(len(self._joints))
            self._hold_sent = True
        self._set_motors(
            self.world.robot,
            self._joints,
            pybullet.POSITION_CONTROL,
            targetPositions=q.tolist(),
            targetVelocities=qd.tolist(),
            forces=self._forces,
            positionGains=[0.2] * len(self._joints),
            velocityGains=[1.0] * len(self._joints),
        )

    def _execute(
        self, traj: JointTrajectory, stops_at_call: int, guard: Callable[[], bool] | None = None
    ) -> MoveResult:
        """Stream ``traj``; ``stopped`` if a stop came after the motion's call began (``stops_at_call``:
        the stop count then), so a stop during the planning is not forgotten."""
        self._traj, self._t0 = traj, self.world.time_s
        status: MoveStatus = "done"
        goal = traj.sample(traj.duration_s).q_rad
        deadline = self._t0 + traj.duration_s + 0.5
        while True:
            self.world.step()
            t = self.world.time_s - self._t0
            if self._stops != stops_at_call:
                status = "stopped"
                break
            if guard is not None and guard():
                status = "contact"
                break
            if t >= traj.duration_s:
                err = float(np.max(np.abs(self.joint_state().q_rad - goal)))
                if err < self._settle_tol:
                    break
                if self.world.time_s >= deadline:
                    # Still far from the goal: something the plan did not know holds the arm.
                    if err > self._blocked_tol:
                        status = "blocked"
                    break
        self._hold = self.joint_state().q_rad if status != "done" else goal
        self._hold_sent = False
        self._traj = None
        wrench = self.ft.wrench()
        return MoveResult(
            status, self.world.time_s - self._t0, self.joint_state().q_rad, self.tcp_pose(), wrench
        )

    def _check_target(self, T_world_tcp: np.ndarray) -> None:
        p = np.asarray(T_world_tcp)[:3, 3]
        lo, hi = np.asarray(self.safety.workspace_min_m), np.asarray(self.safety.workspace_max_m)
        if np.any(p < lo) or np.any(p > hi):
            raise MotionRejected(
                f"TCP target {np.round(p, 4).tolist()} m is outside the workspace box {lo.tolist()}..{hi.tolist()}"
            )

    # -- the Arm interface --------------------------------------------------------------
    def joint_state(self) -> JointState:
        """Measured joint positions, velocities and applied torques."""
        with self.world.lock:
            states = self._get_states(self.world.robot, self._joints)
        return JointState(
            q_rad=np.array([s[0] for s in states]),
            qd_rad_s=np.array([s[1] for s in states]),
            effort_nm=np.array([s[3] for s in states]),
            stamp_s=self.world.time_s,
        )

    def tcp_pose(self) -> np.ndarray:
        """T_world_tcp of the measured configuration."""
        return self.kin.fk(self.joint_state().q_rad)

    @_counted_call
    def move_joints(self, q_rad: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        """Jerk-limited time-optimal move to ``q_rad``; refused if beyond limits or colliding."""
        return self._move_joints(q_rad, speed_scale, self._stops)

    def _move_joints(self, q_rad: np.ndarray, speed_scale: float, stops_at_call: int) -> MoveResult:
        q_goal = np.asarray(q_rad, dtype=float)
        self._before_planning()
        try:
            limits = MotionLimits.from_safety(self.safety, speed_scale)
            traj = plan_joint_move(self.joint_state().q_rad, q_goal, limits)
            self.collision.check_path(traj)
        except (LimitViolation, CollisionError) as e:
            raise MotionRejected(str(e)) from e
        return self._execute(traj, stops_at_call)

    @_counted_call
    def move_to_pose(self, T_world_tcp: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        """Joint-space move to the IK solution of ``T_world_tcp`` nearest the current joints;
        when the checked path there hits something, to the nearest other solution (another
        elbow or wrist branch) whose path is clear."""
        stops_at_call = self._stops
        self._check_target(T_world_tcp)
        q_now = self.joint_state().q_rad
        try:
            q = self.kin.ik(T_world_tcp, q_now).q_rad
        except UnreachableError as e:
            raise MotionRejected(str(e)) from e
        try:
            return self._move_joints(q, speed_scale, stops_at_call)
        except MotionRejected as first:
            for other in self.kin.ik_branches(T_world_tcp, q_now):
                if float(np.max(np.abs(other.q_rad - q))) < 0.2:
                    continue  # the branch that was refused
                with contextlib.suppress(MotionRejected):
                    return self._move_joints(other.q_rad, speed_scale, stops_at_call)
            raise first

    def plan_linear(self, T_world_tcp: np.ndarray, speed_m_s: float | None = None) -> JointTrajectory:
        """The checked joint trajectory of a straight-line move (MotionRejected if impossible)."""
        self._check_target(T_world_tcp)
        self._before_planning()
        try:
            traj = plan_linear_move(self.kin, self.joint_state().q_rad, T_world_tcp, self.limits, speed_m_s)
            self.collision.check_path(traj)
        except (UnreachableError, LimitViolation, CollisionError) as e:
            raise MotionRejected(str(e)) from e
        return traj

    @_counted_call
    def move_linear(self, T_world_tcp: np.ndarray, speed_m_s: float | None = None) -> MoveResult:
        """Straight-line TCP move at up to ``speed_m_s`` (default: the safety TCP speed)."""
        stops_at_call = self._stops
        return self._execute(self.plan_linear(T_world_tcp, speed_m_s), stops_at_call)

    @_counted_call
    def guarded_move_linear(
        self, T_world_tcp: np.ndarray, force_threshold_n: float, speed_m_s: float | None = None
    ) -> MoveResult:
        """Straight-line move that ends with ``contact`` once the wrist force exceeds the threshold."""
        stops_at_call = self._stops
        check_force_threshold(force_threshold_n)
        traj = self.plan_linear(T_world_tcp, speed_m_s)
        self.ft.zero()
        self.ft.streaming = True
        self.world.request_fine_steps("arm_guarded_move", True)
        try:
            return self._execute(
                traj, stops_at_call, guard=lambda: self.ft.wrench().force_norm_n > force_threshold_n
            )
        finally:
            self.ft.streaming = False
            self.world.request_fine_steps("arm_guarded_move", False)

    @_counted_call
    def force_move_linear(
        self,
        T_world_tcp: np.ndarray,
        normal_world: np.ndarray,
        force_n: float,
        speed_m_s: float | None = None,
        stop_force_n: float | None = None,
    ) -> MoveResult:
        """Hybrid force–velocity move (see ``Arm.force_move_linear``), as an admittance loop:
        every control period the TCP target advances along the line at ``speed_m_s`` and is
        offset along ``normal_world`` by an offset whose rate is proportional to the force
        error (capped at ``compliance_speed_m_s``); the IK of that target is the joints' next
        set point. A contact move: obstacles are not checked, the offset is bounded instead."""
        stops_at_call = self._stops
        check_force_threshold(force_n)
        if stop_force_n is not None:
            check_force_threshold(stop_force_n)
        n = check_contact_normal(normal_world)
        self._check_target(T_world_tcp)
        speed = min(speed_m_s or 0.05, self.limits.max_tcp_speed_m_s)
        q = self.joint_state().q_rad
        try:
            self.kin.ik(T_world_tcp, q)
        except UnreachableError as e:
            raise MotionRejected(str(e)) from e
        T0 = self.tcp_pose()
        R_world_flange = T0[:3, :3] @ self.kin.T_flange_tcp[:3, :3].T  # the sensor's frame
        p0, p1 = T0[:3, 3], np.asarray(T_world_tcp, dtype=float)[:3, 3]
        R0, R1 = Rotation.from_matrix(T0[:3, :3]), Rotation.from_matrix(np.asarray(T_world_tcp)[:3, :3])
        rotvec = (R0.inv() * R1).as_rotvec()
        length = float(np.linalg.norm(p1 - p0))
        duration = max(length / speed, float(np.linalg.norm(rotvec)) / 0.5, 1e-3)
        travel = (p1 - p0) / length if length > 1e-9 else np.zeros(3)
        gain_m_s_per_n, compliance_speed, max_offset = 0.01, 0.05, 0.06
        offset, t = 0.0, 0.0
        status: MoveStatus = "done"
        self.ft.streaming = True
        self.world.request_fine_steps("arm_force_move", True)
        t0 = self.world.time_s
        resisting0: float | None = None
        self._force_moving = True
        try:
            while True:
                F_world = R_world_flange @ self.ft.wrench().force_n  # the tool keeps its orientation
                pressing_n = -float(F_world @ n)  # what the surface pushes back along -normal
                resisting = -float(F_world @ travel)  # what pushes back against the travel
                if resisting0 is None:
                    resisting0 = max(resisting, 0.0)  # a move may start in contact
                if self._stops != stops_at_call:
                    status = "stopped"
                    break
                if stop_force_n is not None and resisting - resisting0 > stop_force_n:
                    status = "contact"
                    break
                if t >= duration:
                    break
                t = min(t + self._period_s, duration)
                rate = float(
                    np.clip(gain_m_s_per_n * (force_n - pressing_n), -compliance_speed, compliance_speed)
                )
                offset = float(np.clip(offset + rate * self._period_s, -max_offset, max_offset))
                s_path = t / duration
                T = np.eye(4)
                T[:3, :3] = (R0 * Rotation.from_rotvec(rotvec * s_path)).as_matrix()
                T[:3, 3] = p0 + (p1 - p0) * s_path + offset * n
                q_next = self._next_set_point(T, q)
                if q_next is None:  # the line leaves the arm's joints: short of the goal
                    status = "blocked"
                    break
                q = q_next
                self._hold, self._hold_sent = q, False
                self.world.advance(self._period_s)
        finally:
            self._force_moving = False
            self.ft.streaming = False
            self.world.request_fine_steps("arm_force_move", False)
            self._hold, self._hold_sent = self.joint_state().q_rad, False
        return MoveResult(
            status, self.world.time_s - t0, self.joint_state().q_rad, self.tcp_pose(), self.ft.wrench()
        )

    def _next_set_point(self, T_world_tcp: np.ndarray, q_rad: np.ndarray) -> np.ndarray | None:
        """The joints (rad) for the next period's TCP target, from ``q_rad``; None where the arm
        cannot follow: out of reach, or the IK answered on another branch — a joint at its
        limit, the wrist turned through 2 rad in one period and the arm slammed across (a
        real controller faults on that speed)."""
        try:
            q_next = self.kin.ik(T_world_tcp, q_rad).q_rad
        except UnreachableError:
            return None
        if np.any(np.abs(q_next - q_rad) > 2.0 * self.limits.max_velocity * self._period_s):
            return None
        return np.asarray(q_next)

    def hold_current(self) -> None:
        """Hold the measured joints (after the world has put the arm somewhere by hand)."""
        self._hold, self._hold_sent = self.joint_state().q_rad, False

    def stop(self) -> None:
        """Stop the running motion at the next physics step, and a motion call still planning
        (thread-safe); a motion called after the stop runs."""
        with self._stops_lock:
            self._stops += 1

    @property
    def moving(self) -> bool:
        """Whether a motion is being streamed to the joints now."""
        return self._traj is not None or self._force_moving

    @property
    def busy(self) -> bool:
        """Whether a motion call is in progress: still planning, or streaming."""
        return self._calls > 0 or self.moving

    def wrench(self) -> Wrench:
        """The wrist wrench from the F/T sensor."""
        return self.ft.wrench()


class SimCamera:
    """The palm camera: renders the scene from the camera link (OpenCV axes: z forward,
    x right, y down) with pybullet's CPU renderer, only when a frame is read."""

    def __init__(self, world: PhysicsWorld, spec: CameraSpec, camera_link: int) -> None:
        """``camera_link``: the robot link the camera is mounted on (OpenCV axes)."""
        self.world = world
        self.spec = spec
        self._camera_link = camera_link
        self._seq = 0
        self._intr, self._proj = pinhole_projection(
            world.bc, spec.width_px, spec.height_px, spec.hfov_rad, spec.near_m, spec.far_m
        )

    def intrinsics(self) -> CameraIntrinsics:
        """Pinhole intrinsics of the rendered images."""
        return self._intr

    def T_world_camera(self) -> np.ndarray:
        """Pose of the camera (OpenCV axes) in the world."""
        ls = self.world.bc.getLinkState(self.world.robot, self._camera_link, computeForwardKinematics=True)
        T = np.eye(4)
        T[:3, :3] = Rotation.from_quat(ls[5]).as_matrix()
        T[:3, 3] = ls[4]
        return T

    def read(self) -> Frame:
        """Render and return a new frame."""
        with self.world.lock:
            return self._render()

    def _render(self) -> Frame:
        T = self.T_world_camera()
        eye = T[:3, 3]
        fwd = T[:3, 2]
        up = -T[:3, 1]
        view = self.world.bc.computeViewMatrix(eye.tolist(), (eye + fwd).tolist(), up.tolist())
        w, h = self.spec.width_px, self.spec.height_px
        _, _, rgba, _, _ = self.world.bc.getCameraImage(
            w, h, view, self._proj, renderer=pybullet.ER_TINY_RENDERER, flags=pybullet.ER_NO_SEGMENTATION_MASK
        )
        img = np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)
        bgr = np.ascontiguousarray(img[:, :, [2, 1, 0]])
        self._seq += 1
        return Frame(image_bgr=bgr, stamp_s=self.world.time_s, seq=self._seq, intrinsics=self._intr)
