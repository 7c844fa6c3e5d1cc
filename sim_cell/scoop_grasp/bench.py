"""Composition of the simulated SSG bench: the world and its device backends."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from scoopcell.planners.collision import CollisionChecker, cell_obstacles
from scoopcell.planners.grippers.ssg import SsgToolGeometry
from scoopcell.planners.kinematics import ArmKinematics, cell_arm_kinematics
from scoopcell.planners.scoop_grasp.bench_spec import SsgCellSpec
from scoopcell.sim_cell.backends import SimArm, SimForceTorque
from scoopcell.sim_cell.depth_camera import SimDepthCamera
from scoopcell.sim_cell.grippers.ssg_backend import SimScoopHand
from scoopcell.sim_cell.scoop_grasp.world import SsgWorld


@dataclass
class SsgSimCell:
    """The simulated SSG bench: physics world, arm, hand, RGB-D camera, wrist F/T."""

    world: SsgWorld
    arm: SimArm
    hand: SimScoopHand
    camera: SimDepthCamera
    ft: SimForceTorque
    kinematics: ArmKinematics
    collision: CollisionChecker

    def close(self) -> None:
        """Release the physics client."""
        self.world.close()


def ssg_kinematics(cell: SsgCellSpec) -> ArmKinematics:
    """Pinocchio kinematics of the bench's arm with the SSG's TCP (H), in the world frame."""
    return cell_arm_kinematics(cell.arm, cell.gripper.T_flange_tcp(), cell.safety)


def build_ssg_sim_cell(
    cell: SsgCellSpec, seed: int = 0, gui: bool = False, cache_dir: Path | None = None
) -> SsgSimCell:
    """Build the bench's world from the spec and attach the sim backends."""
    world = SsgWorld(cell, seed=seed, gui=gui, cache_dir=cache_dir)
    kin = ssg_kinematics(cell)
    collision = CollisionChecker(
        kin,
        cell_obstacles(cell.furniture, cell.containers),
        SsgToolGeometry(cell.gripper),
        cell.arm.home_q_rad,
    )
    ft = SimForceTorque(world)
    arm = SimArm(world, kin, collision, cell.safety, ft)
    hand = SimScoopHand(world, cell.gripper, world.idx)
    camera = SimDepthCamera(world, cell.depth_camera, seed=seed)
    return SsgSimCell(world, arm, hand, camera, ft, kin, collision)
