"""The KUKA LBR iiwa as an Arm backend, through a Sunrise (Java) application on the robot
controller that speaks the *scoopcell-sunrise v1* line protocol over TCP.

Protocol (one JSON object per line, UTF-8, one request per connection; poses in the robot base
frame, metres and quaternions x y z w):

- ``{"cmd": "state"}`` → ``{"ok": true, "q_rad": [7], "qd_rad_s": [7], "torque_nm": [7],
  "tcp_pose": [x, y, z, qx, qy, qz, qw], "tcp_force": [fx, fy, fz, tx, ty, tz],
  "safety": "ok" | "protective_stop" | "emergency_stop"}``
- ``{"cmd": "ptp", "q_rad": [7], "rel_speed": 0..1}`` → after the motion ``{"ok": true, "status": "done"|"stopped"}``
- ``{"cmd": "lin", "pose": [7], "speed_m_s": v, "force_stop_n": f|null}`` → ``{"ok": true,
  "status": "done"|"contact"|"stopped"}`` (the Sunrise side uses a ForceCondition break
  condition for ``force_stop_n``)
- ``{"cmd": "lin", ..., "compliance": {"normal": [3], "force_n": f}}`` → the same reply: the
  line under a CartesianImpedanceControlMode that is soft along ``normal`` (base frame) and
  adds ``force_n`` along it (a force-controlled slide); ``force_stop_n`` then breaks on the
  force against the direction of travel
- ``{"cmd": "stop"}`` → ``{"ok": true}``, on its own connection, while a motion runs
- errors: ``{"ok": false, "error": "..."}``

Sunrise plans ptp and lin itself (its own jerk-limited profiles), so this backend sends
targets, checks them against our limits and kinematics first, and never streams.
"""

from __future__ import annotations

import json
import socket
import time
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field
from scipy.spatial.transform import Rotation

from scoopcell.devices.command_checks import check_contact_normal, check_force_threshold
from scoopcell.devices.errors import DeviceError, DeviceLost, DeviceNotConnectedError, MotionRejected
from scoopcell.devices.interfaces import JointState, MoveResult, MoveStatus, Wrench
from scoopcell.planners.kinematics import ArmKinematics, UnreachableError
from scoopcell.planners.trajectory import LimitViolation, MotionLimits


class SunriseConfig(BaseModel):
    """Where the Sunrise application listens."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    host: str
    port: Annotated[int, Field(ge=1, le=65535)] = 30300
    connect_timeout_s: Annotated[float, Field(gt=0.0, le=30.0)] = 2.0
    motion_timeout_s: Annotated[float, Field(gt=0.0, le=3600.0)] = 120.0


def _pose7(T: np.ndarray) -> list[float]:
    return [*map(float, T[:3, 3]), *map(float, Rotation.from_matrix(T[:3, :3]).as_quat())]


def _matrix7(v: list[float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_quat(v[3:7]).as_matrix()
    T[:3, 3] = v[:3]
    return T


class SunriseIiwaArm:
    """Arm backend for a KUKA LBR iiwa 7 via the Sunrise line protocol."""

    def __init__(self, config: SunriseConfig, kinematics: ArmKinematics, limits: MotionLimits) -> None:
        self.config, self.kin, self.limits = config, kinematics, limits
        self.T_base_world = np.linalg.inv(kinematics.T_world_base)

    def connect(self) -> None:
        """Check the application answers."""
        self._request({"cmd": "state"}, self.config.connect_timeout_s)

    def disconnect(self) -> None:
        """Nothing is held open between requests."""

    def _request(self, msg: dict[str, Any], timeout_s: float) -> dict[str, Any]:
        try:
            with socket.create_connection(
                (self.config.host, self.config.port), self.config.connect_timeout_s
            ) as s:
                s.settimeout(timeout_s)
                s.sendall((json.dumps(msg) + "\n").encode())
                buf = b""
                while not buf.endswith(b"\n"):
                    chunk = s.recv(65536)
                    if not chunk:
                        raise DeviceLost(
                            f"iiwa at {self.config.host} closed the connection during {msg['cmd']}"
                        )
                    buf += chunk
        except ConnectionRefusedError as e:
            raise DeviceNotConnectedError(
                f"no Sunrise application at {self.config.host}:{self.config.port}"
            ) from e
        except TimeoutError as e:
            raise DeviceLost(
                f"iiwa at {self.config.host} did not answer {msg['cmd']} in {timeout_s:.1f} s"
            ) from e
        except OSError as e:
            raise DeviceLost(f"iiwa at {self.config.host}: {e}") from e
        reply: dict[str, Any] = json.loads(buf)
        if not reply.get("ok"):
            raise DeviceError(f"iiwa refused {msg['cmd']}: {reply.get('error', '?')}")
        return reply

    def _state(self) -> dict[str, Any]:
        return self._request({"cmd": "state"}, self.config.connect_timeout_s)

    def _check_safety(self, st: dict[str, Any]) -> None:
        if st.get("safety", "ok") != "ok":
            raise DeviceError(f"the iiwa is in {st['safety']}")

    def joint_state(self) -> JointState:
        st = self._state()
        return JointState(
            np.asarray(st["q_rad"]), np.asarray(st["qd_rad_s"]), np.asarray(st["torque_nm"]), time.monotonic()
        )

    def tcp_pose(self) -> np.ndarray:
        return np.asarray(self.kin.T_world_base @ _matrix7(self._state()["tcp_pose"]))

    def wrench(self) -> Wrench:
        st = self._state()
        f = np.asarray(st["tcp_force"], float)
        R = _matrix7(st["tcp_pose"])[:3, :3]
        return Wrench(R.T @ f[:3], R.T @ f[3:], time.monotonic())

    def _result(self, status: MoveStatus, t0: float) -> MoveResult:
        st = self._state()
        return MoveResult(
            status,
            time.monotonic() - t0,
            np.asarray(st["q_rad"]),
            self.kin.T_world_base @ _matrix7(st["tcp_pose"]),
        )

    def move_joints(self, q_rad: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        q = np.asarray(q_rad, float)
        if (
            q.shape != self.limits.lower_rad.shape
            or np.any(q < self.limits.lower_rad)
            or np.any(q > self.limits.upper_rad)
        ):
            raise MotionRejected(f"joint target {np.round(q, 3).tolist()} is outside the joint limits")
        try:
            self.limits.scaled(speed_scale)
        except LimitViolation as e:
            raise MotionRejected(str(e)) from e
        self._check_safety(self._state())
        t0 = time.monotonic()
        r = self._request(
            {"cmd": "ptp", "q_rad": q.tolist(), "rel_speed": speed_scale}, self.config.motion_timeout_s
        )
        return self._result(r["status"], t0)

    def move_to_pose(self, T_world_tcp: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        try:
            q = self.kin.ik(T_world_tcp, self.joint_state().q_rad).q_rad
        except UnreachableError as e:
            raise MotionRejected(str(e)) from e
        return self.move_joints(q, speed_scale)

    def _lin(
        self,
        T_world_tcp: np.ndarray,
        speed_m_s: float | None,
        force_stop_n: float | None,
        compliance: dict[str, Any] | None = None,
    ) -> MoveResult:
        st = self._state()
        self._check_safety(st)
        try:
            self.kin.ik(T_world_tcp, np.asarray(st["q_rad"]))
        except UnreachableError as e:
            raise MotionRejected(str(e)) from e
        speed = min(speed_m_s or self.limits.max_tcp_speed_m_s, self.limits.max_tcp_speed_m_s)
        t0 = time.monotonic()
        msg = {
            "cmd": "lin",
            "pose": _pose7(self.T_base_world @ T_world_tcp),
            "speed_m_s": speed,
            "force_stop_n": force_stop_n,
        }
        if compliance is not None:
            msg["compliance"] = compliance
        return self._result(self._request(msg, self.config.motion_timeout_s)["status"], t0)

    def move_linear(self, T_world_tcp: np.ndarray, speed_m_s: float | None = None) -> MoveResult:
        return self._lin(T_world_tcp, speed_m_s, None)

    def guarded_move_linear(
        self, T_world_tcp: np.ndarray, force_threshold_n: float, speed_m_s: float | None = None
    ) -> MoveResult:
        check_force_threshold(force_threshold_n)
        return self._lin(T_world_tcp, speed_m_s, force_threshold_n)

    def force_move_linear(
        self,
        T_world_tcp: np.ndarray,
        normal_world: np.ndarray,
        force_n: float,
        speed_m_s: float | None = None,
        stop_force_n: float | None = None,
    ) -> MoveResult:
        """The force-controlled slide as a ``lin`` with ``compliance`` (see the protocol)."""
        check_force_threshold(force_n)
        if stop_force_n is not None:
            check_force_threshold(stop_force_n)
        n_base = self.T_base_world[:3, :3] @ check_contact_normal(normal_world)
        compliance = {"normal": n_base.tolist(), "force_n": float(force_n)}
        return self._lin(T_world_tcp, speed_m_s, stop_force_n, compliance)

    def stop(self) -> None:
        self._request({"cmd": "stop"}, self.config.connect_timeout_s)
