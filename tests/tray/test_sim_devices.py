"""The simulated arm, gripper, F/T sensor and camera behave like the devices they stand for."""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from scoopcell.behaviors.cell_machine import CellController
from scoopcell.behaviors.engine import CheckedDevice, Preempted
from scoopcell.behaviors.top_down import T_world_tcp_down
from scoopcell.behaviors.tray.machine import TRAY_MACHINE
from scoopcell.devices.errors import MotionRejected
from scoopcell.devices.interfaces import Arm, Camera, ForceTorqueSensor, Gripper
from scoopcell.sim_cell.tray.cell import SimCell


def _item_in_tcp(sim: SimCell, body: int) -> np.ndarray:
    T = sim.arm.tcp_pose()
    p = np.asarray(sim.world.bc.getBasePositionAndOrientation(body)[0])
    return (np.linalg.inv(T) @ np.r_[p, 1.0])[:3]


def test_backends_satisfy_the_device_protocols(sim: SimCell) -> None:
    assert isinstance(sim.arm, Arm)
    assert isinstance(sim.gripper, Gripper)
    assert isinstance(sim.camera, Camera)
    assert isinstance(sim.ft, ForceTorqueSensor)


def test_item_on_closed_scoops_rides_full_speed_moves_and_falls_when_opened(sim: SimCell) -> None:
    world, arm = sim.world, sim.arm
    start = T_world_tcp_down((0.45, 0.0, 0.25), 0.0)
    arm.move_to_pose(start)
    sim.gripper.close()
    # Drop a meatball onto the closed scoops from 1 cm above them.
    T = arm.tcp_pose()
    drop = T[:3, 3] + np.array([0.0, 0.0, 0.003 + 0.015 + 0.01])
    item = world.spawn("meatball", (float(drop[0]), float(drop[1])), float(drop[2]) - 0.015, 0.0)
    world.advance(0.6)
    rel = _item_in_tcp(sim, item.body)
    assert np.linalg.norm(rel[:2]) < 0.03 and -0.03 < rel[2] < 0.0  # on the plate (tool z points down)

    peak = np.zeros(6)

    def watch() -> None:
        peak[:] = np.maximum(peak, np.abs(arm.joint_state().qd_rad_s))

    world.add_step_hook(watch)
    q0 = arm.joint_state().q_rad
    q1 = q0 + np.array([-1.0, 0.25, -0.3, 0.05, 0.0, 0.8])
    arm.move_joints(q1, speed_scale=1.0)
    arm.move_joints(q0, speed_scale=1.0)
    T_far = arm.tcp_pose()
    T_far[:3, 3] += [0.0, -0.30, 0.0]
    arm.move_linear(T_far)  # at the configured max TCP speed
    limits = np.asarray(world.cell.safety.max_joint_speed_rad_s)
    assert np.max(peak / limits) > 0.9  # some joint really ran at its speed limit
    rel = _item_in_tcp(sim, item.body)
    assert np.linalg.norm(rel[:2]) < 0.05 and -0.03 < rel[2] < 0.0, f"item left the scoops: {rel}"

    sim.gripper.open(0.12)
    world.advance(0.8)
    p = world.item_position(item)
    assert p[2] < 0.03  # fell to the table
    assert _item_in_tcp(sim, item.body)[2] > 0.15


def test_gripper_opens_to_the_asked_width_and_reports_state(sim: SimCell) -> None:
    s = sim.gripper.open(0.08)
    assert s.opening_m == pytest.approx(0.08, abs=0.004)
    assert not s.moving
    s = sim.gripper.close(0.5)
    assert s.opening_m < 0.01
    with pytest.raises(MotionRejected):
        sim.gripper.close(1.5)
    with pytest.raises(MotionRejected):
        sim.gripper.open(float("nan"))


def test_guarded_move_stops_on_contact(sim: SimCell, cell) -> None:
    arm = sim.arm
    src = cell.container("bin_table")
    x, y, z = src.pose.xyz_m
    arm.move_to_pose(T_world_tcp_down((x, y, z + 0.05), 0.0))
    sim.gripper.close()
    r = arm.guarded_move_linear(
        T_world_tcp_down((x, y, z - 0.004), 0.0), force_threshold_n=5.0, speed_m_s=0.05
    )
    assert r.status == "contact"
    assert r.wrench is not None and r.wrench.force_norm_n > 5.0
    assert r.wrench.force_n[2] < 0  # the floor pushes the gripper back along -tool z
    assert r.T_world_tcp[2, 3] > z - 0.004


def test_stop_from_another_thread_ends_the_motion(sim: SimCell) -> None:
    arm = sim.arm
    q0 = arm.joint_state().q_rad
    result: list = []
    t = threading.Thread(
        target=lambda: result.append(arm.move_joints(q0 + np.array([-1.5, 0, 0, 0, 0, 0]), 0.2))
    )
    t.start()
    deadline = time.monotonic() + 30.0
    while sim.world.time_s < 0.5 and t.is_alive() and time.monotonic() < deadline:
        time.sleep(0.001)
    arm.stop()
    t.join(timeout=20)
    assert result and result[0].status == "stopped"
    q_stop = arm.joint_state().q_rad
    sim.world.advance(0.5)
    assert np.max(np.abs(arm.joint_state().q_rad - q_stop)) < 0.02  # holds where it stopped
    assert q0[0] - q_stop[0] < 1.0  # stopped well before the 1.5 rad target


def test_camera_frame_has_intrinsics_and_sees_food(sim: SimCell, cell) -> None:
    src = cell.container("bin_table")
    x, y, z = src.pose.xyz_m
    sim.world.spawn("carrot", (x, y), z, 0.0)
    sim.arm.move_to_pose(T_world_tcp_down((x, y, z + 0.17), 0.0))
    sim.gripper.open(0.14)
    f = sim.camera.read()
    assert f.image_bgr.shape == (cell.camera.height_px, cell.camera.width_px, 3)
    assert f.intrinsics.fx_px > 0 and f.seq == 1
    b, g, r = (f.image_bgr[..., i].astype(int) for i in range(3))
    orange = (r > 150) & (g > 60) & (g < 170) & (b < 80)
    assert orange.sum() > 200  # the carrot is in view
    ys, xs = np.nonzero(orange)
    # It lies under the camera: near the image centre.
    assert abs(xs.mean() - f.intrinsics.cx_px) < 0.15 * cell.camera.width_px
    assert abs(ys.mean() - f.intrinsics.cy_px) < 0.15 * cell.camera.height_px


def test_closed_scoops_carry_the_rated_payload(cell, items, tmp_path) -> None:
    """A 600 g weight (the DSG's payload is 650 g) rests on the closed scoops through a move."""
    from scoopcell.planners.tray.cell_spec import ItemCatalogue, ItemSpec
    from scoopcell.sim_cell.tray.cell import build_sim_cell

    weight = ItemSpec(
        shape="box",
        size_m=(0.07, 0.07, 0.02),
        mass_kg=0.6,
        lateral_friction=0.5,
        compliance={
            "contact_stiffness_n_m": 50000.0,
            "contact_damping_n_s_m": 100.0,
            "damage_force_n": 100.0,
        },
        colour_rgb=(90, 90, 90),
    )
    catalogue = ItemCatalogue(items={**items.items, "weight": weight})
    sim = build_sim_cell(cell, catalogue, cache_dir=tmp_path / "models")
    try:
        sim.arm.move_to_pose(T_world_tcp_down((0.45, 0.0, 0.25), 0.0))
        sim.gripper.close()
        p = sim.arm.tcp_pose()[:3, 3]
        body = sim.world.spawn("weight", (float(p[0]), float(p[1])), float(p[2]) + 0.003 + 0.005, 0.0)
        sim.world.advance(0.6)
        before = sim.gripper.state()
        T = sim.arm.tcp_pose()
        T[:3, 3] += [0.0, -0.2, 0.05]
        sim.arm.move_linear(T, speed_m_s=0.25)
        rel = _item_in_tcp(sim, body.body)
        assert np.linalg.norm(rel[:2]) < 0.03 and -0.03 < rel[2] < 0.0, f"the weight left the scoops: {rel}"
        after = sim.gripper.state()
        assert after.opening_m < 0.01 and before.opening_m < 0.01  # the scoops did not part
    finally:
        sim.close()


def test_an_estop_between_the_check_and_the_motion_still_stops_the_arm(sim) -> None:
    """The race a supervisor's estop can win: the skill's check passes, the estop stops the
    (still idle) arm, then the motion reaches the arm. The simulated arm, like a real one,
    forgets a stop that came before its motion; the checked device must stop it anyway."""
    ctl = CellController(stop_arm=sim.arm.stop, task_machine=TRAY_MACHINE)
    assert ctl.command("start").ok
    ctl.homed()
    checks: list[str] = []

    def check_then_estop() -> None:
        if not ctl.working:
            raise Preempted(ctl.state_name)
        checks.append(ctl.state_name)
        if len(checks) == 1:
            assert ctl.command("estop").ok  # lands after the check, before the motion starts

    arm = CheckedDevice(sim.arm, frozenset({"move_joints"}), check_then_estop, stop=sim.arm.stop)
    q0 = sim.arm.joint_state().q_rad
    result = arm.move_joints(q0 + np.array([-1.5, 0, 0, 0, 0, 0]), 0.5)
    assert ctl.state == "estopped"
    assert result.status == "stopped"
    assert abs(result.q_rad[0] - q0[0]) < 0.75  # stopped on its way (this sim runs faster than real time)
    with pytest.raises(Preempted):
        arm.move_joints(q0)  # and nothing more is sent


def test_a_stop_while_the_motion_is_planned_stops_it(sim: SimCell, monkeypatch) -> None:
    """A stop that comes after the motion's call but before it streams (while the path is
    checked) stops it: a withdrawn arm node or a supervisor's estop must not lose it."""
    arm, check_path = sim.arm, sim.arm.collision.check_path

    def stopped_while_checking(traj):  # type: ignore[no-untyped-def]
        arm.stop()
        return check_path(traj)

    monkeypatch.setattr(arm.collision, "check_path", stopped_while_checking)
    q0 = arm.joint_state().q_rad
    result = arm.move_joints(q0 + np.array([-1.0, 0, 0, 0, 0, 0]), 0.5)
    assert result.status == "stopped" and abs(result.q_rad[0] - q0[0]) < 0.01
    monkeypatch.setattr(arm.collision, "check_path", check_path)
    assert arm.move_joints(q0 + np.array([-0.2, 0, 0, 0, 0, 0]), 0.5).status == "done"  # the next one runs
