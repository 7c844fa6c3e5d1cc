"""The generated Double-Scoop Gripper has the thesis's geometry and loads in both engines."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pybullet
import pytest
from pybullet_utils.bullet_client import BulletClient

from scoopcell.planners.robot_models import load_arm_model
from scoopcell.planners.tray.cell_spec import CellSpec
from scoopcell.sim_cell.grippers import dsg_model
from scoopcell.sim_cell.robot_assembly import build_arm_with_gripper_urdf


def test_scoop_plate_is_a_thin_wedge(cell: CellSpec) -> None:
    g = cell.gripper
    mesh = dsg_model.wedge_plate_mesh(g)
    assert mesh.is_convex
    lo, hi = mesh.bounds
    assert hi[0] - lo[0] == pytest.approx(g.scoop_depth_m)
    assert hi[1] - lo[1] == pytest.approx(g.scoop_width_m)
    assert (hi[0] - lo[0]) * (hi[1] - lo[1]) == pytest.approx(60e-4)  # 60 cm² per scoop
    tip = mesh.vertices[np.isclose(mesh.vertices[:, 0], lo[0])]
    assert np.ptp(tip[:, 2]) == pytest.approx(g.scoop_tip_thickness_m)


def test_tip_runs_flat_over_the_sweep_and_width_inverts(cell: CellSpec) -> None:
    g = cell.gripper
    w, L = g.pivot_offset_m, g.finger_drop_m
    depth = [L * math.cos(a) + (w - 0.001) * math.sin(a) for a in np.linspace(0, g.flat_sweep_rad, 30)]
    assert max(depth) - min(depth) < 0.005  # the tip stays within 5 mm of the floor line
    for width in (0.03, 0.06, 0.10):
        a = g.open_angle_for_width(width)
        assert 2 * g.tip_half_opening_m(a) == pytest.approx(width, abs=1e-6)


@pytest.mark.parametrize("arm", ["ur5", "iiwa7"])
def test_arm_with_gripper_loads_in_pybullet(arm: str, cell: CellSpec, tmp_path: Path) -> None:
    urdf = build_arm_with_gripper_urdf(
        load_arm_model(arm),
        "dsg",
        cell.gripper.model_dump_json(),
        lambda d: dsg_model.gripper_urdf_parts(cell.gripper, d),
        tmp_path,
    )
    bc = BulletClient(connection_mode=pybullet.DIRECT)
    try:
        body = bc.loadURDF(str(urdf), useFixedBase=True)
        names = {bc.getJointInfo(body, j)[1].decode() for j in range(bc.getNumJoints(body))}
        assert set(dsg_model.FINGER_JOINTS) | set(dsg_model.HINGE_JOINTS) <= names
        total = sum(
            bc.getDynamicsInfo(body, link)[0]
            for link in range(bc.getNumJoints(body))
            if "dsg" in bc.getJointInfo(body, link)[12].decode()
        )
        assert total == pytest.approx(cell.gripper.mass_kg, rel=0.05)
    finally:
        bc.disconnect()


def test_camera_pose_matches_the_generated_model(sim) -> None:
    """The spec's T_tcp_camera is where the simulated palm camera really is."""
    T_world_cam = sim.camera.T_world_camera()
    expected = sim.arm.tcp_pose() @ sim.world.cell.gripper.T_tcp_camera()
    np.testing.assert_allclose(T_world_cam, expected, atol=1e-6)


def test_the_scoop_collides_as_its_thin_wedge_not_a_padded_hull(cell: CellSpec) -> None:
    """The plate's collision is flat boxes (whose margin lies inside their faces): the lowest
    runs the whole depth at the 0.4 mm tip thickness with its underside on the plate's bottom
    face, the ones above step back along the chamfer, and together they are the plate's
    thickness — no 1 mm shell that would blunt the tip and float the plate off a floor."""
    g = cell.gripper
    steps = dsg_model.wedge_plate_steps(g)
    x0, z0, sx0, sz0 = steps[0]
    assert sx0 == pytest.approx(g.scoop_depth_m) and sz0 == pytest.approx(g.scoop_tip_thickness_m)
    assert z0 + sz0 / 2 == pytest.approx(0.0)  # the underside, on the bottom face (z = 0)
    assert x0 - sx0 / 2 == pytest.approx(-g.scoop_depth_m)  # reaching the tip
    starts = [x - sx / 2 for x, _, sx, _ in steps]
    assert starts == sorted(starts) and starts[-1] == pytest.approx(-g.scoop_depth_m + g.scoop_wedge_length_m)
    assert sum(sz for *_, sz in steps) == pytest.approx(g.scoop_thickness_m)
    assert all(x + sx / 2 == pytest.approx(0.0) for x, _, sx, _ in steps)  # all up to the outer edge
