"""Ruckig moves and straight-line moves respect every configured limit."""

from __future__ import annotations

import numpy as np
import pytest

from scoopcell.planners.kinematics import ArmKinematics
from scoopcell.planners.robot_models import load_arm_model
from scoopcell.planners.trajectory import LimitViolation, MotionLimits, plan_joint_move, plan_linear_move
from scoopcell.planners.tray.cell_spec import CellSpec


@pytest.fixture()
def limits(cell: CellSpec) -> MotionLimits:
    return MotionLimits.from_safety(cell.safety)


def test_joint_move_respects_velocity_acceleration_and_jerk(limits: MotionLimits) -> None:
    rng = np.random.default_rng(3)
    for _ in range(10):
        q0 = rng.uniform(-2.5, 2.5, 6)
        q1 = rng.uniform(-2.5, 2.5, 6)
        traj = plan_joint_move(q0, q1, limits)
        dt = 1e-3
        t = np.arange(0.0, traj.duration_s + dt, dt)
        s = [traj.sample(float(x)) for x in t]
        qd = np.array([x.qd_rad_s for x in s])
        qdd = np.array([x.qdd_rad_s2 for x in s])
        jerk = np.diff(qdd, axis=0) / dt
        assert np.all(np.abs(qd) <= limits.max_velocity * (1 + 1e-6))
        assert np.all(np.abs(qdd) <= limits.max_acceleration * (1 + 1e-6))
        assert np.all(np.abs(jerk) <= limits.max_jerk * 1.01)
        np.testing.assert_allclose(s[0].q_rad, q0, atol=1e-9)
        np.testing.assert_allclose(s[-1].q_rad, q1, atol=1e-6)
        np.testing.assert_allclose(s[-1].qd_rad_s, 0.0, atol=1e-6)


def test_slower_speed_scale_gives_a_longer_move(cell: CellSpec) -> None:
    q0, q1 = np.zeros(6), np.full(6, 1.0)
    fast = plan_joint_move(q0, q1, MotionLimits.from_safety(cell.safety, 1.0))
    slow = plan_joint_move(q0, q1, MotionLimits.from_safety(cell.safety, 0.25))
    assert slow.duration_s > 2.0 * fast.duration_s


def test_joint_target_beyond_limits_is_refused(limits: MotionLimits) -> None:
    with pytest.raises(LimitViolation, match="joint 2"):
        plan_joint_move(np.zeros(6), np.array([0, 0, 4.0, 0, 0, 0]), limits)


def test_linear_move_stays_on_the_line_within_tcp_speed(cell: CellSpec, limits: MotionLimits) -> None:
    kin = ArmKinematics(
        load_arm_model("ur5"),
        cell.arm.base_pose.matrix(),
        cell.gripper.T_flange_tcp(),
        limits.lower_rad,
        limits.upper_rad,
    )
    q0 = np.asarray(cell.arm.home_q_rad)
    T0 = kin.fk(q0)
    T1 = T0.copy()
    T1[:3, 3] += [-0.10, 0.20, -0.15]
    traj = plan_linear_move(kin, q0, T1, limits, speed_m_s=0.4)
    p0, p1 = T0[:3, 3], T1[:3, 3]
    u = (p1 - p0) / np.linalg.norm(p1 - p0)
    ts = np.linspace(0.0, traj.duration_s, 200)
    ps = np.array([kin.fk(traj.sample(float(t)).q_rad)[:3, 3] for t in ts])
    off_line = np.linalg.norm((ps - p0) - np.outer((ps - p0) @ u, u), axis=1)
    assert off_line.max() < 1e-3
    speed = np.linalg.norm(np.diff(ps, axis=0), axis=1) / np.diff(ts)
    assert speed.max() <= 0.4 * 1.05
    assert np.linalg.norm(ps[-1] - p1) < 1e-3
    # Every joint limit holds along the streamed path, not only the velocity.
    dt = 1e-3
    fine = np.arange(0.0, traj.duration_s, dt)
    samples = [traj.sample(float(t)) for t in fine]
    qd = np.array([x.qd_rad_s for x in samples])
    qdd = np.array([x.qdd_rad_s2 for x in samples])
    jerk = np.diff(qdd, axis=0) / dt
    assert np.all(np.abs(qd) <= limits.max_velocity * 1.01)
    assert np.all(np.abs(qdd) <= limits.max_acceleration * 1.01)
    assert np.all(np.abs(jerk) <= limits.max_jerk * 1.01)
    np.testing.assert_allclose(samples[0].qd_rad_s, 0.0, atol=1e-9)  # starts at rest
