"""Composition of a whole simulated cell: the world and its four device backends."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from scoopcell.planners.collision import CollisionChecker, cell_obstacles
from scoopcell.planners.grippers.dsg import DsgToolGeometry
from scoopcell.planners.kinematics import ArmKinematics, cell_arm_kinematics
from scoopcell.planners.tray.cell_spec import CellSpec, ItemCatalogue
from scoopcell.sim_cell.backends import SimArm, SimCamera, SimForceTorque
from scoopcell.sim_cell.grippers.dsg_backend import SimGripper
from scoopcell.sim_cell.tray.world import SimWorld


@dataclass
class SimCell:
    """A simulated cell: the physics world and the devices behaviors talk to."""

    world: SimWorld
    arm: SimArm
    gripper: SimGripper
    camera: SimCamera
    ft: SimForceTorque
    kinematics: ArmKinematics

    def close(self) -> None:
        """Release the physics client."""
        self.world.close()


def make_kinematics(cell: CellSpec, arm_model=None) -> ArmKinematics:
    """Pinocchio kinematics of the cell's arm with the gripper's TCP, in the world frame."""
    return cell_arm_kinematics(cell.arm, cell.gripper.T_flange_tcp(), cell.safety, arm_model)


def build_sim_cell(
    cell: CellSpec, items: ItemCatalogue, seed: int = 0, gui: bool = False, cache_dir: Path | None = None
) -> SimCell:
    """Build the world from the specs and attach the sim backends."""
    world = SimWorld(cell, items, seed=seed, gui=gui, cache_dir=cache_dir)
    kin = make_kinematics(cell, world.arm_model)
    collision = CollisionChecker(
        kin,
        cell_obstacles(cell.furniture, cell.containers),
        DsgToolGeometry(cell.gripper),
        cell.arm.home_q_rad,
    )
    ft = SimForceTorque(world)
    fingers = list(world.idx.finger_joints)

    def size_finger_envelope() -> None:
        with world.lock:
            states = world.bc.getJointStates(world.robot, fingers)
        collision.set_finger_angle(max(s[0] for s in states))

    arm = SimArm(world, kin, collision, cell.safety, ft, before_planning=size_finger_envelope)
    gripper = SimGripper(world, cell.gripper, world.idx)
    camera = SimCamera(world, cell.camera, world.idx.camera_link)
    return SimCell(world=world, arm=arm, gripper=gripper, camera=camera, ft=ft, kinematics=kin)
