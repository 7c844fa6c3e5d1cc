"""The device interfaces behaviors depend on, and the messages they exchange.

Behaviors hold objects that satisfy these Protocols: a sim backend, a zenoh client or a test
fake. Frames: ``W`` is the cell's world frame (table top at z = 0); ``TCP`` is the gripper's
tool frame; wrenches are in the TCP-aligned frame (the flange frame, whose z points out of
the flange) and are the force the environment applies to the gripper. Times are seconds.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal, Protocol, runtime_checkable

import numpy as np

MoveStatus = Literal["done", "contact", "stopped", "blocked"]  # blocked: the goal was not reached


@dataclass(frozen=True)
class JointState:
    """Measured joint positions (rad), velocities (rad/s) and efforts (N·m) at ``stamp_s``."""

    q_rad: np.ndarray
    qd_rad_s: np.ndarray
    effort_nm: np.ndarray
    stamp_s: float


@dataclass(frozen=True)
class Wrench:
    """Force (N) and torque (N·m) on the gripper, in the TCP-aligned flange frame."""

    force_n: np.ndarray
    torque_nm: np.ndarray
    stamp_s: float

    @property
    def force_norm_n(self) -> float:
        """Magnitude of the force in newtons."""
        return float(np.linalg.norm(self.force_n))


@dataclass(frozen=True)
class MoveResult:
    """How a motion ended: ``done`` (reached), ``contact`` (a guarded move met its force
    threshold) or ``stopped`` (stop() was called), with the final state."""

    status: MoveStatus
    duration_s: float
    q_rad: np.ndarray
    T_world_tcp: np.ndarray
    wrench: Wrench | None = None


@dataclass(frozen=True)
class GripperState:
    """Motor positions (rad at the horn), loads (fraction of stall torque, signed), the scoop
    tip opening (m) and whether a motor is still moving."""

    motor_position_rad: tuple[float, ...]
    motor_load: tuple[float, ...]
    opening_m: float
    moving: bool
    stamp_s: float


@dataclass(frozen=True)
class CameraIntrinsics:
    """Pinhole intrinsics in pixels and the distortion coefficients (OpenCV order)."""

    width_px: int
    height_px: int
    fx_px: float
    fy_px: float
    cx_px: float
    cy_px: float
    distortion: tuple[float, ...] = field(default=(0.0, 0.0, 0.0, 0.0, 0.0))

    def matrix(self) -> np.ndarray:
        """The 3x3 camera matrix K."""
        return np.array([[self.fx_px, 0.0, self.cx_px], [0.0, self.fy_px, self.cy_px], [0.0, 0.0, 1.0]])


@dataclass(frozen=True)
class Frame:
    """One colour image (BGR, uint8, H×W×3) with its capture time and sequence number."""

    image_bgr: np.ndarray
    stamp_s: float
    seq: int
    intrinsics: CameraIntrinsics


@runtime_checkable
class Arm(Protocol):
    """A position-controlled arm with a wrist force sensor. Motions block until they end."""

    def joint_state(self) -> JointState: ...

    def tcp_pose(self) -> np.ndarray:
        """T_world_tcp, 4x4, metres."""
        ...

    def move_joints(self, q_rad: np.ndarray, speed_scale: float = 1.0) -> MoveResult: ...

    def move_to_pose(self, T_world_tcp: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        """Joint-space move to the IK solution of ``T_world_tcp`` nearest the current joints."""
        ...

    def move_linear(self, T_world_tcp: np.ndarray, speed_m_s: float | None = None) -> MoveResult: ...

    def guarded_move_linear(
        self, T_world_tcp: np.ndarray, force_threshold_n: float, speed_m_s: float | None = None
    ) -> MoveResult:
        """Move in a straight line until the wrist force exceeds the threshold (status
        ``contact``) or the target is reached (``done``). The sensor is zeroed at the start."""
        ...

    def force_move_linear(
        self,
        T_world_tcp: np.ndarray,
        normal_world: np.ndarray,
        force_n: float,
        speed_m_s: float | None = None,
        stop_force_n: float | None = None,
    ) -> MoveResult:
        """Hybrid force–velocity move: follow the straight line to ``T_world_tcp`` while the arm
        is compliant along ``normal_world`` (a world direction) and keeps pressing ``force_n``
        along it — a scoop sliding down a wall or along a floor in contact. Ends ``contact``
        when the force against the direction of travel rises ``stop_force_n`` above what it
        was at the start (if given; a slide may start in contact), ``blocked`` where the line
        leaves what the arm's joints can follow, ``done`` at the end of the line. The sensor is
        not zeroed (the move may start in contact): forces are read against the last tare
        (``guarded_move_linear`` zeroes)."""
        ...

    def stop(self) -> None:
        """Stop any motion now (from any thread); the running motion returns ``stopped``."""
        ...

    def wrench(self) -> Wrench: ...


@runtime_checkable
class Gripper(Protocol):
    """The Double-Scoop Gripper: open the scoops to a tip opening, or close them under a load limit."""

    def open(self, opening_m: float, wait: bool = True) -> GripperState: ...

    def close(self, effort: float = 1.0, wait: bool = True) -> GripperState:
        """Close the scoops with at most ``effort`` × the motors' stall torque (0 < effort ≤ 1)."""
        ...

    def state(self) -> GripperState: ...

    def stop(self) -> None: ...


@runtime_checkable
class Camera(Protocol):
    """A colour camera; ``read`` returns the newest frame."""

    def intrinsics(self) -> CameraIntrinsics: ...

    def read(self) -> Frame: ...


@runtime_checkable
class ForceTorqueSensor(Protocol):
    """A wrist force/torque sensor."""

    def wrench(self) -> Wrench: ...

    def zero(self) -> None:
        """Take the current reading as the new zero (tare)."""
        ...


@dataclass(frozen=True)
class ScoopHandState:
    """The Soft ScoopGripper's four motors as joint angles (rad): the two dovetails (right,
    left), each finger's mean flexion (the tendon's synergy angle; right, left) and the scoop
    hinge; each motor's load (fraction of its torque limit, signed); whether any still moves."""

    dovetail_rad: tuple[float, float]
    flex_rad: tuple[float, float]
    scoop_rad: float
    load: tuple[float, float, float, float]  # dovetail r, dovetail l, fingers, scoop
    moving: bool
    stamp_s: float


@runtime_checkable
class ScoopHand(Protocol):
    """The Soft ScoopGripper: dovetails turn each finger's flexion plane (θ = 0: toward the
    scoop, θR < 0 and θL > 0 inward), one tendon flexes both fingers together until they stop
    on what they touch, a second tendon closes the scoop toward the fingers."""

    def set_dovetails(self, theta_r_rad: float, theta_l_rad: float, wait: bool = True) -> ScoopHandState: ...

    def flex_fingers(self, effort: float = 1.0, wait: bool = True) -> ScoopHandState:
        """Pull the finger tendon with at most ``effort`` × its torque (0 < effort ≤ 1)."""
        ...

    def extend_fingers(self, wait: bool = True) -> ScoopHandState: ...

    def close_scoop(self, effort: float = 1.0, wait: bool = True) -> ScoopHandState: ...

    def open_scoop(self, wait: bool = True) -> ScoopHandState: ...

    def state(self) -> ScoopHandState: ...

    def stop(self) -> None: ...


@dataclass(frozen=True)
class SynergyHandState:
    """A one-motor synergy hand (the Pisa/IIT SoftHand): the tendon's closure (0 open, 1 the
    synergy's full target), the mean flexion of its joints (rad), the motor's load (fraction
    of its limit), whether anything still moves."""

    closure: float
    mean_flex_rad: float
    load: float
    moving: bool
    stamp_s: float


@runtime_checkable
class SynergyHand(Protocol):
    """A hand of one adaptive synergy: one motor pulls a tendon that closes every digit until
    each stops on what it touches."""

    def close(self, effort: float = 1.0, wait: bool = True) -> SynergyHandState:
        """Pull the tendon with at most ``effort`` × its torque (0 < effort ≤ 1)."""
        ...

    def open(self, wait: bool = True) -> SynergyHandState: ...

    def state(self) -> SynergyHandState: ...

    def stop(self) -> None: ...


@dataclass(frozen=True)
class RgbdFrame:
    """One colour image (BGR uint8 H×W×3) and its registered depth (m along the optical axis,
    float32 H×W; 0 where nothing was measured), the camera's pose T_world_camera (OpenCV axes:
    z forward, x right, y down) and its intrinsics."""

    image_bgr: np.ndarray
    depth_m: np.ndarray
    T_world_camera: np.ndarray
    intrinsics: CameraIntrinsics
    stamp_s: float
    seq: int


@runtime_checkable
class DepthCamera(Protocol):
    """A fixed RGB-D camera; ``read_rgbd`` returns the newest registered frame."""

    def intrinsics(self) -> CameraIntrinsics: ...

    def read_rgbd(self) -> RgbdFrame: ...
