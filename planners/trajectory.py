"""Time-parametrised joint motions: jerk-limited point-to-point moves with ruckig, and
straight-line Cartesian moves sampled through the IK.

All trajectories are in joint space (radians, seconds) and answer ``sample(t)`` with position,
velocity and acceleration; a backend streams them to the arm at its control period.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass, field
from typing import Protocol

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Trajectory
from scipy.spatial.transform import Rotation, Slerp

from planners.cell_spec import SafetyLimits
from planners.kinematics import ArmKinematics


class LimitViolation(ValueError):
    """A requested motion cannot be executed within the configured safety limits."""


@dataclass(frozen=True)
class MotionLimits:
    """Per-joint velocity (rad/s), acceleration (rad/s²) and jerk (rad/s³) limits, and TCP speed (m/s)."""

    max_velocity: np.ndarray
    max_acceleration: np.ndarray
    max_jerk: np.ndarray
    max_tcp_speed_m_s: float
    lower_rad: np.ndarray
    upper_rad: np.ndarray

    @classmethod
    def from_safety(cls, s: SafetyLimits, speed_scale: float = 1.0) -> MotionLimits:
        """Limits from the cell's safety config, velocities scaled by ``speed_scale`` (0, 1]."""
        if not 0.0 < speed_scale <= 1.0:
            raise LimitViolation(f"speed_scale {speed_scale} must be in (0, 1]")
        return cls(
            max_velocity=np.asarray(s.max_joint_speed_rad_s) * speed_scale,
            max_acceleration=np.asarray(s.max_joint_acc_rad_s2),
            max_jerk=np.asarray(s.max_joint_jerk_rad_s3),
            max_tcp_speed_m_s=s.max_tcp_speed_m_s * speed_scale,
            lower_rad=np.asarray(s.joint_lower_rad),
            upper_rad=np.asarray(s.joint_upper_rad),
        )

    def scaled(self, speed_scale: float) -> MotionLimits:
        """The same limits with velocities (and TCP speed) scaled by ``speed_scale`` (0, 1]."""
        if not 0.0 < speed_scale <= 1.0:
            raise LimitViolation(f"speed_scale {speed_scale} must be in (0, 1]")
        return MotionLimits(
            self.max_velocity * speed_scale,
            self.max_acceleration,
            self.max_jerk,
            self.max_tcp_speed_m_s * speed_scale,
            self.lower_rad,
            self.upper_rad,
        )


@dataclass(frozen=True)
class JointSample:
    """The commanded state at one instant."""

    q_rad: np.ndarray
    qd_rad_s: np.ndarray
    qdd_rad_s2: np.ndarray


class JointTrajectory(Protocol):
    """What a backend needs to stream a motion."""

    @property
    def duration_s(self) -> float: ...

    def sample(self, t_s: float) -> JointSample: ...


@dataclass
class RuckigTrajectory:
    """A time-optimal, jerk-limited point-to-point joint trajectory computed by ruckig."""

    trajectory: Trajectory
    q_start_rad: np.ndarray
    q_goal_rad: np.ndarray

    @property
    def duration_s(self) -> float:
        return float(self.trajectory.duration)

    def sample(self, t_s: float) -> JointSample:
        pos, vel, acc = self.trajectory.at_time(min(max(t_s, 0.0), self.duration_s))
        return JointSample(np.asarray(pos), np.asarray(vel), np.asarray(acc))


def plan_joint_move(
    q_start_rad: np.ndarray,
    q_goal_rad: np.ndarray,
    limits: MotionLimits,
    qd_start_rad_s: np.ndarray | None = None,
) -> RuckigTrajectory:
    """The time-optimal jerk-limited move from ``q_start_rad`` (at rest unless a velocity is
    given) to rest at ``q_goal_rad``. Raises LimitViolation for a goal outside the joint limits."""
    q0 = np.asarray(q_start_rad, dtype=float)
    q1 = np.asarray(q_goal_rad, dtype=float)
    bad = np.flatnonzero((q1 < limits.lower_rad - 1e-9) | (q1 > limits.upper_rad + 1e-9))
    if bad.size:
        j = int(bad[0])
        raise LimitViolation(
            f"joint {j} target {q1[j]:.4f} rad is outside [{limits.lower_rad[j]:.4f}, {limits.upper_rad[j]:.4f}]"
        )
    dof = q0.size
    otg = Ruckig(dof)
    inp = InputParameter(dof)
    inp.current_position = q0.tolist()
    inp.current_velocity = (np.zeros(dof) if qd_start_rad_s is None else np.asarray(qd_start_rad_s)).tolist()
    inp.current_acceleration = [0.0] * dof
    inp.target_position = q1.tolist()
    inp.target_velocity = [0.0] * dof
    inp.target_acceleration = [0.0] * dof
    inp.max_velocity = limits.max_velocity.tolist()
    inp.max_acceleration = limits.max_acceleration.tolist()
    inp.max_jerk = limits.max_jerk.tolist()
    traj = Trajectory(dof)
    result = otg.calculate(inp, traj)
    if result not in (Result.Working, Result.Finished):
        raise LimitViolation(f"ruckig could not plan the move: {result}")
    return RuckigTrajectory(traj, q0, q1)


@dataclass
class SampledTrajectory:
    """A joint path sampled at fixed times (from a Cartesian move), linearly interpolated."""

    times_s: np.ndarray
    q_rad: np.ndarray
    qd_rad_s: np.ndarray = field(init=False)

    def __post_init__(self) -> None:
        self._times = [float(t) for t in self.times_s]
        self.qd_rad_s = (
            np.gradient(self.q_rad, self.times_s, axis=0)
            if len(self.times_s) > 1
            else np.zeros_like(self.q_rad)
        )

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1])

    def sample(self, t_s: float) -> JointSample:
        n = len(self._times)
        if n == 1:
            return JointSample(self.q_rad[0], np.zeros(self.q_rad.shape[1]), np.zeros(self.q_rad.shape[1]))
        t = min(max(t_s, 0.0), self._times[-1])
        i = min(max(bisect.bisect_right(self._times, t) - 1, 0), n - 2)
        a = (t - self._times[i]) / (self._times[i + 1] - self._times[i])
        q = self.q_rad[i] + a * (self.q_rad[i + 1] - self.q_rad[i])
        qd = self.qd_rad_s[i] + a * (self.qd_rad_s[i + 1] - self.qd_rad_s[i])
        return JointSample(q, qd, np.zeros_like(q))


def _path_profile(length: float, v_max: float, a_max: float, j_max: float) -> Trajectory:
    otg = Ruckig(1)
    inp = InputParameter(1)
    inp.current_position = [0.0]
    inp.target_position = [length]
    inp.max_velocity = [v_max]
    inp.max_acceleration = [a_max]
    inp.max_jerk = [j_max]
    traj = Trajectory(1)
    otg.calculate(inp, traj)
    return traj


def plan_linear_move(
    kin: ArmKinematics,
    q_start_rad: np.ndarray,
    T_world_tcp_goal: np.ndarray,
    limits: MotionLimits,
    speed_m_s: float | None = None,
    period_s: float = 0.01,
    tcp_acc_m_s2: float = 1.5,
    max_angular_speed_rad_s: float = 1.5,
) -> SampledTrajectory:
    """A straight-line TCP move (translation lerp, rotation slerp) at up to ``speed_m_s``.

    The path parameter follows a jerk-limited ruckig profile; every sample is solved by IK
    warm-started from the previous one. Raises UnreachableError when a point of the line is out
    of reach, and LimitViolation when a joint would jump (a singularity or a flip) or exceed its
    velocity limit even at a slower pace.
    """
    speed = min(speed_m_s or limits.max_tcp_speed_m_s, limits.max_tcp_speed_m_s)
    T0 = kin.fk(q_start_rad)
    T1 = np.asarray(T_world_tcp_goal, dtype=float)
    dp = T1[:3, 3] - T0[:3, 3]
    rots = Rotation.from_matrix(np.stack([T0[:3, :3], T1[:3, :3]]))
    angle = float((rots[0].inv() * rots[1]).magnitude())
    # One path parameter s in metres-equivalent; rotation counts by the speed ratio.
    length = max(float(np.linalg.norm(dp)), angle * speed / max_angular_speed_rad_s, 1e-6)
    slerp = Slerp([0.0, 1.0], rots)
    for scale in (1.0, 0.5, 0.25):
        prof = _path_profile(length, speed * scale, tcp_acc_m_s2, 20.0 * tcp_acc_m_s2)
        n = max(int(np.ceil(prof.duration / period_s)), 1)
        times = np.linspace(0.0, prof.duration, n + 1)
        s_all = np.clip([prof.at_time(float(t))[0][0] / length for t in times[1:]], 0.0, 1.0)
        R_all = slerp(s_all).as_matrix()  # one vectorised slerp for the whole line
        qs = [np.asarray(q_start_rad, dtype=float)]
        T = np.eye(4)
        for s_i, R in zip(s_all, R_all, strict=True):
            T[:3, :3] = R
            T[:3, 3] = T0[:3, 3] + s_i * dp
            qs.append(kin.ik(T, qs[-1]).q_rad)
        q = np.stack(qs)
        step = np.abs(np.diff(q, axis=0))
        if np.any(step > 0.2):
            raise LimitViolation("the straight line passes a singularity or needs a joint flip")
        qd = np.abs(np.gradient(q, times, axis=0)) if len(times) > 1 else np.zeros_like(q)
        if np.all(qd <= limits.max_velocity * 1.001):
            return SampledTrajectory(times, q)
    raise LimitViolation(
        "the straight line needs joint speeds beyond the limits even at a quarter of the TCP speed"
    )
