"""Composition of the simulated SoftHand bench: the world and its device backends."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from scoopcell.planners.collision import CollisionChecker, cell_obstacles
from scoopcell.planners.grippers.scoop_part import ScoopParams
from scoopcell.planners.grippers.soft_hand import SoftHandToolGeometry
from scoopcell.planners.kinematics import ArmKinematics, cell_arm_kinematics
from scoopcell.planners.scoop_design.bench_spec import SoftHandCellSpec
from scoopcell.sim_cell.backends import SimArm, SimForceTorque
from scoopcell.sim_cell.depth_camera import SimDepthCamera
from scoopcell.sim_cell.grippers.soft_hand_backend import SimSoftHand
from scoopcell.sim_cell.scoop_design.softhand_world import SoftHandWorld


@dataclass
class SoftHandSimCell:
    """The simulated SoftHand bench: physics world, arm, hand, RGB-D camera, wrist F/T."""

    world: SoftHandWorld
    arm: SimArm
    hand: SimSoftHand
    camera: SimDepthCamera
    ft: SimForceTorque
    kinematics: ArmKinematics

    def close(self) -> None:
        """Release the physics client."""
        self.world.close()


def build_softhand_sim_cell(
    cell: SoftHandCellSpec,
    scoop: ScoopParams | None = None,
    seed: int = 0,
    gui: bool = False,
    cache_dir: Path | None = None,
) -> SoftHandSimCell:
    """Build the bench's world (``scoop`` on the palm, if given) and attach the sim backends."""
    world = SoftHandWorld(cell, scoop, seed=seed, gui=gui, cache_dir=cache_dir)
    kin = cell_arm_kinematics(cell.arm, cell.gripper.T_flange_hand(), cell.safety)
    collision = CollisionChecker(
        kin,
        cell_obstacles(cell.furniture, cell.containers),
        SoftHandToolGeometry(cell.gripper),
        cell.arm.home_q_rad,
    )
    ft = SimForceTorque(world)
    arm = SimArm(world, kin, collision, cell.safety, ft)
    hand = SimSoftHand(world, cell.gripper, world.idx.hand)
    camera = SimDepthCamera(world, cell.depth_camera, seed=seed)
    return SoftHandSimCell(world, arm, hand, camera, ft, kin)
