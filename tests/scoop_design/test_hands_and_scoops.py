"""The simplified Pisa/IIT SoftHand in PyBullet: its adaptive synergy wraps every digit on a
sphere, and a designed scoop mounts on its palm with the plate it was asked for."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet
import pytest

from scoopcell.planners.grippers.scoop_part import ScoopParams
from scoopcell.planners.grippers.soft_hand import SoftHandSpec
from scoopcell.planners.specs import SimSpec
from scoopcell.sim_cell.grippers.scoop_part import scoop_plate_mesh, write_scoop_part_urdf
from scoopcell.sim_cell.grippers.soft_hand_backend import SimSoftHand, SoftHandJoints
from scoopcell.sim_cell.grippers.soft_hand_model import phalanx_link_names, write_soft_hand_urdf
from scoopcell.sim_cell.physics_world import PhysicsWorld


def _hand_over_sphere(tmp_path: Path, radius_m: float, scoop: ScoopParams | None = None):
    spec = SoftHandSpec()
    world = PhysicsWorld(SimSpec())
    bc = world.bc
    urdf = write_soft_hand_urdf(tmp_path / "softhand.urdf", spec, scoop)
    hand = bc.loadURDF(str(urdf), basePosition=(0.0, 0.0, 2 * radius_m + 0.005), useFixedBase=True)
    ball_shape = bc.createCollisionShape(pybullet.GEOM_SPHERE, radius=radius_m)
    ball = bc.createMultiBody(0.0, ball_shape, basePosition=(0.0, 0.0, radius_m))
    joints = SoftHandJoints.find(bc, hand, spec)
    return world, spec, hand, ball, SimSoftHand(world, spec, joints)


def _digits_touching(world: PhysicsWorld, spec: SoftHandSpec, hand: int, ball: int) -> set[str]:
    bc = world.bc
    link_of = {bc.getJointInfo(hand, j)[12].decode(): j for j in range(bc.getNumJoints(hand))}
    touching_links = {c[3] for c in bc.getContactPoints(bodyA=hand, bodyB=ball)}
    return {d.name for d in spec.digits if any(link_of[n] in touching_links for n in phalanx_link_names(d))}


@pytest.mark.parametrize("radius_m", [0.03, 0.04])
def test_soft_hand_closes_on_a_sphere_with_every_digit(tmp_path: Path, radius_m: float) -> None:
    world, spec, hand, ball, softhand = _hand_over_sphere(tmp_path, radius_m)
    leaning_in = {d.name for d in spec.digits if d.splay_rad < 0}  # the thumb, tucked under the palm
    assert leaning_in == {"thumb"}
    try:
        world.advance(0.2)
        # open: only a digit leaning in under the palm may rest on the object, folded by it
        assert _digits_touching(world, spec, hand, ball) <= leaning_in
        state = softhand.close(effort=1.0)
        touching = _digits_touching(world, spec, hand, ball)
        assert touching == {d.name for d in spec.digits}, f"only {sorted(touching)} touch"
        # wrapped, not all the way: the joints stopped short of the synergy's full target
        assert state.mean_flex_rad < 0.95 * spec.max_synergy_rad
        softhand.open()
        world.advance(0.5)
        assert _digits_touching(world, spec, hand, ball) <= leaning_in
    finally:
        world.close()


def test_scoop_part_has_the_plate_it_was_asked_for(tmp_path: Path) -> None:
    params = ScoopParams(dx_m=0.06, dy_m=-0.01, length_m=0.085, width_m=0.062, yaw_rad=0.2)
    mesh = scoop_plate_mesh(params, thickness_m=0.004)
    extent = mesh.bounds[1] - mesh.bounds[0]
    assert extent == pytest.approx([0.004, 0.062, 0.085], abs=1e-9)
    assert mesh.is_watertight
    # mounted: the plate hangs at (δx, δy) turned by γs, its extent in the world as asked
    world = PhysicsWorld(SimSpec())
    try:
        body = world.bc.loadURDF(
            str(write_scoop_part_urdf(tmp_path / "scoop.urdf", params)), useFixedBase=True
        )
        plate = next(
            j
            for j in range(world.bc.getNumJoints(body))
            if world.bc.getJointInfo(body, j)[12] == b"scoop_plate"
        )
        pos, quat = world.bc.getLinkState(body, plate)[4:6]
        assert np.asarray(pos) == pytest.approx([0.06, -0.01, 0.0], abs=1e-6)
        yaw = world.bc.getEulerFromQuaternion(quat)[2]
        assert yaw == pytest.approx(0.2, abs=1e-6)
        # PyBullet's box around it (collision margin aside): as tall as the plate, hanging down
        lo, hi = (np.asarray(v) for v in world.bc.getAABB(body, plate))
        margin = (hi[2] - lo[2] - 0.085) / 2
        assert 0.0 <= margin < 0.005
        assert lo[2] + margin == pytest.approx(-0.085, abs=1e-4)
    finally:
        world.close()


def test_soft_hand_mounts_a_scoop_on_a_passive_hinge(tmp_path: Path) -> None:
    params = ScoopParams(dx_m=0.06, dy_m=0.0, length_m=0.07, width_m=0.06, yaw_rad=0.0)
    world, _spec, hand, _ball, softhand = _hand_over_sphere(tmp_path, 0.035, params)
    try:
        assert softhand.joints.scoop_hinge is not None
        softhand.close()
        angle = world.bc.getJointState(hand, softhand.joints.scoop_hinge)[0]
        assert abs(angle) < 0.5  # held by its spring, within its limits
    finally:
        world.close()


def test_a_designed_scoop_mounts_on_the_ssg_in_place_of_its_own(tmp_path: Path) -> None:
    from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
    from scoopcell.sim_cell.grippers.ssg_model import DOVETAIL_JOINTS, SCOOP_JOINT, write_ssg_urdf

    part = ScoopParams(dx_m=0.072, dy_m=0.008, length_m=0.06, width_m=0.05, yaw_rad=0.0)
    original = SoftScoopGripperSpec()
    spec = original.with_scoop_part(part)
    assert spec.geometry().scoop_length_m == 0.06 and spec.geometry().scoop_width_m == 0.05
    world = PhysicsWorld(SimSpec())
    try:
        bc = world.bc
        body = bc.loadURDF(str(write_ssg_urdf(tmp_path / "ssg.urdf", spec)), useFixedBase=True)
        joints = {
            bc.getJointInfo(body, j)[1].decode(): bc.getJointInfo(body, j)
            for j in range(bc.getNumJoints(body))
        }
        # joint frames on the palm (PyBullet gives them from the palm's centre of mass)
        hinge = np.asarray(joints[SCOOP_JOINT][14])
        right, left = (np.asarray(joints[j][14]) for j in DOVETAIL_JOINTS)
        assert (right + left)[1] / 2 - hinge[1] == pytest.approx(0.008, abs=1e-6)  # δy across
        # the plate 22 mm farther from the fingers than the original one (δx 72 against 50 mm)
        assert right[2] - hinge[2] == pytest.approx(original.finger_axis_height_m + 0.022, abs=1e-6)
        lo, hi = (np.asarray(v) for v in bc.getAABB(body, joints[SCOOP_JOINT][0]))
        margin = (hi[1] - lo[1] - 0.05) / 2
        assert 0.0 <= margin < 0.005
        assert hi[0] - lo[0] - 2 * margin == pytest.approx(0.06, abs=1e-3)
    finally:
        world.close()
