"""Ruckig moves and straight-line moves respect every configured limit."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.planners.kinematics import ArmKinematics
from scoopcell.planners.robot_models import load_arm_model
from scoopcell.planners.trajectory import LimitViolation, MotionLimits, plan_joint_move, plan_linear_move
from scoopcell.planners.tray.cell_spec import CellSpec
from scoopcell.sim_cell.scoop_grasp.bench import ssg_kinematics
from tests.conftest import ROOT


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


def test_a_scoop_tilted_back_near_a_singularity_is_still_a_line_within_the_limits() -> None:
    """The primitives bench's UR5 with the scoop on the table, tilting it back 21° about its
    width while rising 24 mm: a few centimetres that turn the wrist 0.4 rad. The TCP-paced line
    (even at a quarter speed) read the IK samples' noise as jerk and was refused, so the cell fell
    back on a joint move that swung the hand through the air; now the same line is paced by its
    joints: on the line, at its end, every limit kept."""
    cell = load_ssg_cell(ROOT / "config" / "cells" / "ssg_ur5_primitives.yaml")
    kin = ssg_kinematics(cell)
    limits = MotionLimits.from_safety(cell.safety)
    q0 = np.array([-0.48, -1.56, 2.53, -2.84, -1.05, -2.59])  # from a trial's lift, tall object
    T0 = kin.fk(q0)
    T1 = T0.copy()
    T1[:3, :3] = T0[:3, :3] @ Rotation.from_euler("y", -0.37).as_matrix()
    T1[2, 3] += 0.024
    traj = plan_linear_move(kin, q0, T1, limits, speed_m_s=0.03)
    ts = np.arange(0.0, traj.duration_s, 1e-3)
    samples = [traj.sample(float(t)) for t in ts]
    poses = [kin.fk(x.q_rad) for x in samples[::20]]
    p0, p1 = T0[:3, 3], T1[:3, 3]
    u = (p1 - p0) / np.linalg.norm(p1 - p0)
    ps = np.array([T[:3, 3] for T in poses])
    assert np.linalg.norm((ps - p0) - np.outer((ps - p0) @ u, u), axis=1).max() < 1.5e-3
    T_end = kin.fk(traj.sample(traj.duration_s).q_rad)
    assert np.linalg.norm(T_end[:3, 3] - p1) < 1e-3
    assert (Rotation.from_matrix(T_end[:3, :3]).inv() * Rotation.from_matrix(T1[:3, :3])).magnitude() < 0.01
    qd = np.array([x.qd_rad_s for x in samples])
    qdd = np.array([x.qdd_rad_s2 for x in samples])
    assert np.all(np.abs(qd) <= limits.max_velocity * 1.01)
    assert np.all(np.abs(qdd) <= limits.max_acceleration * 1.01)
    assert np.all(np.abs(np.diff(qdd, axis=0) / 1e-3) <= limits.max_jerk * 1.01)
