"""The UR5 over RTDE (the ``ur-rtde`` package) as an Arm backend.

Joint moves are our own ruckig trajectories streamed with ``servoJ`` at the controller's
500 Hz; straight-line moves use the controller's ``moveL`` (asynchronous, so ``stop`` can cut
them); guarded moves zero the wrist sensor and stop ``moveL`` when the TCP force exceeds the
threshold; ``stop`` calls ``stopJ``/``stopL`` at once; freedrive (for recording
demonstrations) is the controller's ``teachMode``. Protective and emergency stops are
checked before and during every motion and reported by ``safety_status``. Poses cross the
interface in the world frame and go to the robot in its base frame.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from scipy.spatial.transform import Rotation

from scoopcell.devices.command_checks import check_contact_normal, check_force_threshold
from scoopcell.devices.errors import DeviceError, DeviceNotConnectedError, MotionRejected
from scoopcell.devices.interfaces import JointState, MoveResult, MoveStatus, Wrench
from scoopcell.planners.kinematics import ArmKinematics, UnreachableError
from scoopcell.planners.trajectory import LimitViolation, MotionLimits, plan_joint_move


class URConfig(BaseModel):
    """How to reach the robot and how to stream to it."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    host: str
    servo_period_s: Annotated[float, Field(gt=0.0, le=0.02)] = 0.002
    servo_lookahead_s: Annotated[float, Field(ge=0.03, le=0.2)] = 0.1
    servo_gain: Annotated[float, Field(ge=100, le=2000)] = 300
    linear_acc_m_s2: Annotated[float, Field(gt=0.0, le=5.0)] = 1.2
    stop_deceleration: Annotated[float, Field(gt=0.0, le=20.0)] = 4.0


def pose_vector(T: np.ndarray) -> list[float]:
    """UR's [x, y, z, rx, ry, rz] (metres, rotation vector in radians) of a 4x4 pose."""
    return [*map(float, T[:3, 3]), *map(float, Rotation.from_matrix(T[:3, :3]).as_rotvec())]


def pose_matrix(v: list[float]) -> np.ndarray:
    """The 4x4 pose of UR's [x, y, z, rx, ry, rz]."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(v[3:6]).as_matrix()
    T[:3, 3] = v[:3]
    return T


@dataclass(frozen=True)
class SafetyStatus:
    """The controller's safety state."""

    safety_mode: int
    protective_stopped: bool
    emergency_stopped: bool


def _default_control(host: str) -> Any:
    import rtde_control

    return rtde_control.RTDEControlInterface(host)


def _default_receive(host: str) -> Any:
    import rtde_receive

    return rtde_receive.RTDEReceiveInterface(host)


class URRtdeArm:
    """Arm backend for a UR5 (any e-Series/CB3 arm ur-rtde supports)."""

    def __init__(
        self,
        config: URConfig,
        kinematics: ArmKinematics,
        limits: MotionLimits,
        T_flange_tcp: np.ndarray,
        control_factory: Callable[[str], Any] = _default_control,
        receive_factory: Callable[[str], Any] = _default_receive,
    ) -> None:
        self.config, self.kin, self.limits = config, kinematics, limits
        self.T_world_base = kinematics.T_world_base
        self.T_base_world = np.linalg.inv(self.T_world_base)
        self.T_flange_tcp = T_flange_tcp
        self._control_factory, self._receive_factory = control_factory, receive_factory
        self.control: Any = None
        self.receive: Any = None
        self._stop = threading.Event()

    def connect(self) -> None:
        """Open both RTDE interfaces and set the TCP offset of the gripper."""
        try:
            self.receive = self._receive_factory(self.config.host)
            self.control = self._control_factory(self.config.host)
        except RuntimeError as e:
            raise DeviceNotConnectedError(f"UR at {self.config.host}: {e}") from e
        self.control.setTcp(pose_vector(self.T_flange_tcp))

    def disconnect(self) -> None:
        """Stop any motion and close both interfaces."""
        if self.control is not None:
            self.control.stopScript()
            self.control.disconnect()
        if self.receive is not None:
            self.receive.disconnect()
        self.control = self.receive = None

    def __enter__(self) -> URRtdeArm:
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.disconnect()

    # -- state --------------------------------------------------------------------------
    def _rx(self) -> Any:
        if self.receive is None:
            raise DeviceNotConnectedError("the UR RTDE interfaces are not connected")
        return self.receive

    def safety_status(self) -> SafetyStatus:
        """Safety mode and protective / emergency stop flags."""
        r = self._rx()
        return SafetyStatus(
            int(r.getSafetyMode()), bool(r.isProtectiveStopped()), bool(r.isEmergencyStopped())
        )

    def _check_safety(self) -> None:
        s = self.safety_status()
        if s.protective_stopped or s.emergency_stopped:
            kind = "emergency" if s.emergency_stopped else "protective"
            raise DeviceError(f"the UR is in a {kind} stop (safety mode {s.safety_mode})")

    def joint_state(self) -> JointState:
        r = self._rx()
        return JointState(
            np.asarray(r.getActualQ()),
            np.asarray(r.getActualQd()),
            np.asarray(r.getActualCurrent()),
            time.monotonic(),
        )

    def tcp_pose(self) -> np.ndarray:
        return np.asarray(self.T_world_base @ pose_matrix(list(self._rx().getActualTCPPose())))

    def _base_force(self) -> np.ndarray:
        """The force on the tool (N) in the robot base frame, as the controller reports it."""
        return np.asarray(self._rx().getActualTCPForce(), float)[:3]

    def wrench(self) -> Wrench:
        """TCP force/torque, rotated from the base frame into the TCP frame."""
        f = np.asarray(self._rx().getActualTCPForce(), float)
        R_base_tcp = pose_matrix(list(self._rx().getActualTCPPose()))[:3, :3]
        return Wrench(R_base_tcp.T @ f[:3], R_base_tcp.T @ f[3:], time.monotonic())

    # -- motions ------------------------------------------------------------------------
    def _result(self, status: MoveStatus, t0: float) -> MoveResult:
        return MoveResult(
            status, time.monotonic() - t0, self.joint_state().q_rad, self.tcp_pose(), self.wrench()
        )

    def move_joints(self, q_rad: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        """Stream a ruckig trajectory with servoJ; refused beyond the joint limits."""
        self._check_safety()
        try:
            limits = self.limits.scaled(speed_scale)
            traj = plan_joint_move(self.joint_state().q_rad, np.asarray(q_rad, float), limits)
        except LimitViolation as e:
            raise MotionRejected(str(e)) from e
        c, cfg = self.control, self.config
        self._stop.clear()
        t0 = time.monotonic()
        status: MoveStatus = "done"
        n = int(np.ceil(traj.duration_s / cfg.servo_period_s))
        for k in range(n + 1):
            t_start = c.initPeriod()
            if self._stop.is_set():
                status = "stopped"
                break
            s = traj.sample(k * cfg.servo_period_s)
            c.servoJ(s.q_rad.tolist(), 0.0, 0.0, cfg.servo_period_s, cfg.servo_lookahead_s, cfg.servo_gain)
            c.waitPeriod(t_start)
            if k % 50 == 0:
                self._check_safety()
        c.servoStop(cfg.stop_deceleration)
        return self._result(status, t0)

    def move_to_pose(self, T_world_tcp: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        try:
            q = self.kin.ik(T_world_tcp, self.joint_state().q_rad).q_rad
        except UnreachableError as e:
            raise MotionRejected(str(e)) from e
        return self.move_joints(q, speed_scale)

    def _prepare_linear(self, T_world_tcp: np.ndarray, speed_m_s: float | None) -> float:
        """Refuse an unsafe or unreachable straight-line target; the TCP speed clipped to the limit."""
        self._check_safety()
        try:
            self.kin.ik(T_world_tcp, self.joint_state().q_rad)
        except UnreachableError as e:
            raise MotionRejected(str(e)) from e
        return min(speed_m_s or self.limits.max_tcp_speed_m_s, self.limits.max_tcp_speed_m_s)

    def _move_l(
        self, T_world_tcp: np.ndarray, speed_m_s: float | None, guard: Callable[[], bool] | None
    ) -> MoveResult:
        speed = self._prepare_linear(T_world_tcp, speed_m_s)
        c = self.control
        self._stop.clear()
        t0 = time.monotonic()
        c.moveL(pose_vector(self.T_base_world @ T_world_tcp), speed, self.config.linear_acc_m_s2, True)
        status: MoveStatus = "done"
        while c.getAsyncOperationProgress() >= 0:  # < 0: the asynchronous move has finished
            if self._stop.is_set():
                status = "stopped"
                break
            if guard is not None and guard():
                status = "contact"
                break
            self._check_safety()
            time.sleep(self.config.servo_period_s)
        if status != "done":
            c.stopL(self.config.stop_deceleration)
        return self._result(status, t0)

    def move_linear(self, T_world_tcp: np.ndarray, speed_m_s: float | None = None) -> MoveResult:
        return self._move_l(T_world_tcp, speed_m_s, None)

    def guarded_move_linear(
        self, T_world_tcp: np.ndarray, force_threshold_n: float, speed_m_s: float | None = None
    ) -> MoveResult:
        check_force_threshold(force_threshold_n)
        self.control.zeroFtSensor()
        return self._move_l(T_world_tcp, speed_m_s, lambda: self.wrench().force_norm_n > force_threshold_n)

    def force_move_linear(
        self,
        T_world_tcp: np.ndarray,
        normal_world: np.ndarray,
        force_n: float,
        speed_m_s: float | None = None,
        stop_force_n: float | None = None,
        compliance_speed_m_s: float = 0.05,
    ) -> MoveResult:
        """Hybrid force–velocity move: ``moveL`` toward the target while ``forceMode`` keeps a
        constant ``force_n`` along ``normal_world`` (the robot is compliant along that axis only,
        up to ``compliance_speed_m_s``). This is how a scoop slides down a wall or along a floor
        in contact. ``forceMode`` is refreshed every servo period, as the controller requires."""
        check_force_threshold(force_n)
        if stop_force_n is not None:
            check_force_threshold(stop_force_n)
        n_base = self.T_base_world[:3, :3] @ check_contact_normal(normal_world)
        travel_base = self.T_base_world[:3, :3] @ (np.asarray(T_world_tcp)[:3, 3] - self.tcp_pose()[:3, 3])
        travel_base /= max(float(np.linalg.norm(travel_base)), 1e-9)
        # A task frame whose z axis is the contact normal (base frame, at the base origin).
        R = Rotation.align_vectors([n_base], [[0.0, 0.0, 1.0]])[0].as_matrix()
        T_task = np.eye(4)
        T_task[:3, :3] = R
        task = pose_vector(T_task)
        selection = [0, 0, 1, 0, 0, 0]
        wrench = [0.0, 0.0, float(force_n), 0.0, 0.0, 0.0]
        limits = [2.0, 2.0, compliance_speed_m_s, 1.0, 1.0, 1.0]  # speed limit on the compliant axis
        speed = self._prepare_linear(T_world_tcp, speed_m_s)
        c = self.control
        self._stop.clear()
        t0 = time.monotonic()
        c.forceMode(task, selection, wrench, 2, limits)
        c.moveL(pose_vector(self.T_base_world @ T_world_tcp), speed, self.config.linear_acc_m_s2, True)
        status: MoveStatus = "done"
        resisting0: float | None = None
        try:
            while c.getAsyncOperationProgress() >= 0:
                t_start = c.initPeriod()
                if self._stop.is_set():
                    status = "stopped"
                    c.stopL(self.config.stop_deceleration)
                    break
                resisting = -float(self._base_force() @ travel_base)
                if resisting0 is None:
                    resisting0 = max(resisting, 0.0)  # a slide may start in contact
                if stop_force_n is not None and resisting - resisting0 > stop_force_n:
                    status = "contact"
                    c.stopL(self.config.stop_deceleration)
                    break
                c.forceMode(task, selection, wrench, 2, limits)
                self._check_safety()
                c.waitPeriod(t_start)
        finally:
            c.forceModeStop()
        return self._result(status, t0)

    # -- freedrive (an operator guiding the arm by hand) ---------------------------------
    def start_freedrive(self) -> None:
        """Teach mode (``teachMode``): the arm yields to the operator's hand; refused in a
        protective or emergency stop."""
        self._check_safety()
        if self.control is None:
            raise DeviceNotConnectedError("the UR RTDE interfaces are not connected")
        self.control.teachMode()

    def end_freedrive(self) -> None:
        """Out of teach mode (``endTeachMode``): the arm holds where it is."""
        if self.control is not None:
            self.control.endTeachMode()

    def stop(self) -> None:
        """Stop now: flag the running motion and tell the controller to decelerate."""
        self._stop.set()
        if self.control is not None:
            self.control.stopJ(self.config.stop_deceleration)
