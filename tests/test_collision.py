"""Planned paths are checked against the shelves, containers and table."""

from __future__ import annotations

import numpy as np
import pytest

from scoopcell.devices.errors import MotionRejected
from scoopcell.planners.collision import CollisionError
from scoopcell.planners.trajectory import MotionLimits, plan_joint_move
from scoopcell.sim_cell.tray.cell import SimCell


def test_home_is_free_and_a_crash_is_named(sim: SimCell) -> None:
    cc = sim.arm.collision
    home = np.asarray(sim.world.cell.arm.home_q_rad)
    assert cc.contacts(home) == []
    down = home.copy()
    down[1] = 0.3  # shoulder lowered: the forearm goes through the table
    hits = cc.contacts(down)
    assert hits and "table" in {h.obstacle for h in hits}
    with pytest.raises(CollisionError, match="would hit"):
        cc.check_configuration(down)


def test_path_through_an_obstacle_is_refused(sim: SimCell) -> None:
    cc = sim.arm.collision
    home = np.asarray(sim.world.cell.arm.home_q_rad)
    down = home.copy()
    down[1] = 0.3
    traj = plan_joint_move(home, down, MotionLimits.from_safety(sim.world.cell.safety))
    with pytest.raises(CollisionError, match=r"the planned path hits (plate|table)"):
        cc.check_path(traj)
    # Only the obstacle itself is allowed: the same path passes when both are declared allowed.
    cc.check_path(traj, allow=frozenset({"plate", "table"}))


def test_sim_arm_refuses_colliding_target_and_does_not_move(sim: SimCell) -> None:
    home = np.asarray(sim.world.cell.arm.home_q_rad)
    before = sim.arm.joint_state().q_rad
    t0 = sim.world.time_s
    down = home.copy()
    down[1] = 0.3
    with pytest.raises(MotionRejected, match="hits"):
        sim.arm.move_joints(down)
    assert sim.world.time_s == t0
    np.testing.assert_allclose(sim.arm.joint_state().q_rad, before, atol=1e-6)


def test_sim_arm_refuses_target_outside_workspace(sim: SimCell) -> None:
    T = sim.arm.tcp_pose()
    T[2, 3] = -0.2  # below the table top
    with pytest.raises(MotionRejected, match="workspace"):
        sim.arm.move_linear(T)


def test_finger_envelope_follows_the_opening(sim: SimCell) -> None:
    """Closed fingers fit 7 cm from a pan wall; wide open, their outer parts would hit it."""
    from scoopcell.behaviors.top_down import T_world_tcp_down

    cell = sim.world.cell
    src = cell.container("bin_table")
    x, y, z = src.pose.xyz_m
    near_wall = T_world_tcp_down((x + src.inner_size_m[0] / 2 - 0.07, y, z + 0.001), 0.0)
    q = sim.kinematics.ik(near_wall, np.asarray(cell.arm.home_q_rad)).q_rad
    cc = sim.arm.collision
    assert cc.contacts(q) == []
    cc.set_finger_angle(0.9)
    assert [(c.robot_part, c.obstacle) for c in cc.contacts(q)] == [("dsg_fingers", "bin_table")]
    cc.set_finger_angle(0.0)
    # The sim arm sizes the envelope from the fingers' real opening before planning.
    sim.gripper.open(0.14)
    with pytest.raises(MotionRejected, match="bin_table"):
        sim.arm.move_to_pose(near_wall)
