"""Time-parametrised joint motions: jerk-limited point-to-point moves with ruckig, and
straight-line Cartesian moves sampled through the IK.

All trajectories are in joint space (radians, seconds) and answer ``sample(t)`` with position,
velocity and acceleration; a backend streams them to the arm at its control period.
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass
from typing import Protocol

import numpy as np
from ruckig import InputParameter, Result, Ruckig, Trajectory
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, Slerp

from scoopcell.planners.kinematics import ArmKinematics
from scoopcell.planners.specs import SafetyLimits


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
    """A joint path through IK samples at known times (from a Cartesian move), interpolated by
    a clamped cubic spline: continuous position, velocity and acceleration, at rest at both
    ends. Evaluated with the spline's own polynomial coefficients (a bisect and a Horner step:
    this runs every control period)."""

    times_s: np.ndarray
    q_rad: np.ndarray

    def __post_init__(self) -> None:
        self._times = [float(t) for t in self.times_s]
        if len(self._times) > 1:
            spline = CubicSpline(self.times_s, self.q_rad, axis=0, bc_type="clamped")
            self._c = spline.c  # (4, segments, dof), highest power first
        else:
            self._c = None

    @property
    def duration_s(self) -> float:
        return float(self.times_s[-1])

    def sample(self, t_s: float) -> JointSample:
        if self._c is None:
            z = np.zeros(self.q_rad.shape[1])
            return JointSample(self.q_rad[0], z, z)
        t = min(max(t_s, 0.0), self._times[-1])
        i = min(max(bisect.bisect_right(self._times, t) - 1, 0), len(self._times) - 2)
        dt = t - self._times[i]
        c3, c2, c1, c0 = self._c[0, i], self._c[1, i], self._c[2, i], self._c[3, i]
        q = ((c3 * dt + c2) * dt + c1) * dt + c0
        qd = (3.0 * c3 * dt + 2.0 * c2) * dt + c1
        qdd = 6.0 * c3 * dt + 2.0 * c2
        return JointSample(q, qd, qdd)

    def max_derivatives(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Per-joint maxima of |velocity|, |acceleration| and |jerk| over the whole spline."""
        if self._c is None:
            z = np.zeros(self.q_rad.shape[1])
            return z, z, z
        c3, c2, c1 = self._c[0], self._c[1], self._c[2]
        h = np.diff(self.times_s)[:, None]
        jerk = np.abs(6.0 * c3).max(axis=0)
        acc = np.maximum(np.abs(2.0 * c2), np.abs(6.0 * c3 * h + 2.0 * c2)).max(axis=0)
        # |velocity| peaks at a segment end or where the acceleration crosses zero inside it.
        v_ends = np.maximum(np.abs(c1), np.abs((3.0 * c3 * h + 2.0 * c2) * h + c1))
        with np.errstate(divide="ignore", invalid="ignore"):
            t_star = np.where(c3 != 0.0, -c2 / (3.0 * c3), -1.0)
        inside = (t_star > 0.0) & (t_star < h)
        v_star = np.where(inside, np.abs((3.0 * c3 * t_star + 2.0 * c2) * t_star + c1), 0.0)
        return np.maximum(v_ends, v_star).max(axis=0), acc, jerk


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
    period_s: float = 0.04,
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
        # Slower retries scale the whole profile (speed, acceleration, jerk), not just the speed.
        prof = _path_profile(length, speed * scale, tcp_acc_m_s2 * scale, 8.0 * tcp_acc_m_s2 * scale)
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
        traj = SampledTrajectory(times, q)
        if _within(traj, limits):
            return traj
    # Near a singularity a small move can turn the joints far: the IK samples' own noise, over
    # the short profile's sample period, reads as jerk. The same line paced by the joints.
    return _joint_paced_line(kin, np.asarray(q_start_rad, dtype=float), T0, T1, limits, speed, period_s)


def _within(traj: SampledTrajectory, limits: MotionLimits) -> bool:
    v, a, j = traj.max_derivatives()
    return bool(
        np.all(v <= limits.max_velocity * 1.001)
        and np.all(a <= limits.max_acceleration * 1.001)
        and np.all(j <= limits.max_jerk * 1.001)
    )


LINE_FIT_TOLERANCE_M = 0.001  # how far (m) the smoothed joint path may leave the line (its turn: 0.01 rad)


def _smooth_joint_path(
    kin: ArmKinematics, q0: np.ndarray, T0: np.ndarray, T1: np.ndarray, n: int = 41
) -> list[np.polynomial.Polynomial]:
    """The joints along the line T0 → T1 as one smooth polynomial per joint in s ∈ [0, 1]
    (the chord q0 → q1 plus s(1 − s)·cubic, fitted to IK samples: exact at both ends, free of
    the samples' noise). LimitViolation where the IK jumps or the fit leaves the line by more
    than ``LINE_FIT_TOLERANCE_M`` (or 0.01 rad)."""
    rots = Rotation.from_matrix(np.stack([T0[:3, :3], T1[:3, :3]]))
    s = np.linspace(0.0, 1.0, n)
    R = Slerp([0.0, 1.0], rots)(s).as_matrix()
    poses = np.tile(np.eye(4), (n, 1, 1))
    poses[:, :3, :3] = R
    poses[:, :3, 3] = T0[:3, 3] + s[:, None] * (T1[:3, 3] - T0[:3, 3])
    qs = [q0]
    for T in poses[1:]:
        qs.append(kin.ik(T, qs[-1]).q_rad)
    q = np.stack(qs)
    if np.any(np.abs(np.diff(q, axis=0)) > 0.2):
        raise LimitViolation("the straight line passes a singularity or needs a joint flip")
    chord = q[0] + s[:, None] * (q[-1] - q[0])
    basis = np.stack([s * (1 - s) * s**k for k in range(4)], axis=1)
    coef, *_ = np.linalg.lstsq(basis, q - chord, rcond=None)
    P = np.polynomial.Polynomial
    x = P([0.0, 1.0])
    bump = [P([0.0, 1.0, -1.0]) * x**k for k in range(4)]
    polys = [
        P([q[0, i], q[-1, i] - q[0, i]])
        + sum((c * b for c, b in zip(coef[:, i], bump, strict=True)), P([0.0]))
        for i in range(q.shape[1])
    ]
    fitted = np.stack([p(s) for p in polys], axis=1)
    for T_fit, T_line in zip((kin.fk(qi) for qi in fitted), poses, strict=True):
        turn = float(
            (Rotation.from_matrix(T_fit[:3, :3]).inv() * Rotation.from_matrix(T_line[:3, :3])).magnitude()
        )
        if np.linalg.norm(T_fit[:3, 3] - T_line[:3, 3]) > LINE_FIT_TOLERANCE_M or turn > 0.01:
            raise LimitViolation("the straight line bends the joints too sharply to follow smoothly")
    return polys


def _joint_paced_line(
    kin: ArmKinematics,
    q0: np.ndarray,
    T0: np.ndarray,
    T1: np.ndarray,
    limits: MotionLimits,
    speed_m_s: float,
    period_s: float,
) -> SampledTrajectory:
    """The line T0 → T1 on its smoothed joint path (``_smooth_joint_path``), its pace set from
    how fast the joints turn per metre of it: the path's speed, acceleration and jerk capped so
    that every joint's stays within ``limits`` (with margins for the path's curvature), then
    halved until the sampled trajectory checks. LimitViolation when even an eighth does not."""
    polys = _smooth_joint_path(kin, q0, T0, T1)
    dp = float(np.linalg.norm(T1[:3, 3] - T0[:3, 3]))
    angle = float((Rotation.from_matrix(T0[:3, :3]).inv() * Rotation.from_matrix(T1[:3, :3])).magnitude())
    length = max(dp, angle * 0.1, 1e-6)  # metres of path; a pure turn counts 10 cm per rad
    s = np.linspace(0.0, 1.0, 201)
    d = [np.stack([p.deriv(k)(s) for p in polys], axis=1) for k in (1, 2, 3)]
    d1, d2, d3 = (np.abs(x).max(axis=0) / length**k + 1e-9 for k, x in enumerate(d, 1))  # per metre^k
    v = min(
        speed_m_s,
        float(np.min(0.9 * limits.max_velocity / d1)),
        float(np.min(np.sqrt(0.4 * limits.max_acceleration / d2))),
        float(np.min(np.cbrt(0.2 * limits.max_jerk / d3))),
    )
    a = float(np.min(0.4 * limits.max_acceleration / d1))
    j = float(np.min(0.2 * limits.max_jerk / d1))
    for scale in (1.0, 0.5, 0.25, 0.125):
        prof = _path_profile(length, v * scale, a * scale, j * scale)
        n = max(int(np.ceil(prof.duration / period_s)), 1)
        times = np.linspace(0.0, prof.duration, n + 1)
        u = np.clip([prof.at_time(float(t))[0][0] / length for t in times], 0.0, 1.0)
        q = np.stack([p(u) for p in polys], axis=1)
        q[0] = q0
        traj = SampledTrajectory(times, q)
        if _within(traj, limits):
            return traj
    raise LimitViolation(
        "the straight line needs joint speeds, accelerations or jerks beyond the limits"
        " even at an eighth of the pace its joints allow"
    )
