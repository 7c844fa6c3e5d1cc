"""Composition of the simulated decluttering cell: the world and its device backends, the
hand chosen by the cell file's gripper model."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

from scoopcell.devices.interfaces import Gripper, ScoopHand
from scoopcell.planners.collision import CollisionChecker, ToolGeometry, cell_obstacles
from scoopcell.planners.declutter.cell_spec import DeclutterCellSpec
from scoopcell.planners.grippers.parallel_jaw import ParallelJawToolGeometry
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec, SsgToolGeometry
from scoopcell.planners.kinematics import ArmKinematics, cell_arm_kinematics
from scoopcell.sim_cell.backends import SimArm, SimForceTorque
from scoopcell.sim_cell.declutter.world import DeclutterWorld
from scoopcell.sim_cell.depth_camera import SimDepthCamera
from scoopcell.sim_cell.grippers.parallel_jaw_backend import SimParallelJaw
from scoopcell.sim_cell.grippers.ssg_backend import SimScoopHand


@dataclass
class DeclutterSimCell:
    """The simulated cell: physics world, arm, hand (a ScoopHand or a Gripper), RGB-D camera, wrist F/T."""

    world: DeclutterWorld
    arm: SimArm
    hand: ScoopHand | Gripper
    camera: SimDepthCamera
    ft: SimForceTorque
    kinematics: ArmKinematics

    def close(self) -> None:
        """Release the physics client."""
        self.world.close()


def declutter_kinematics(cell: DeclutterCellSpec) -> ArmKinematics:
    """Pinocchio kinematics of the cell's arm with its gripper's TCP, in the world frame."""
    return cell_arm_kinematics(cell.arm, cell.gripper.T_flange_tcp(), cell.safety)


def build_declutter_sim_cell(
    cell: DeclutterCellSpec, seed: int = 0, gui: bool = False, cache_dir: Path | None = None
) -> DeclutterSimCell:
    """Build the world from the spec and attach the sim backends."""
    world = DeclutterWorld(cell, seed=seed, gui=gui, cache_dir=cache_dir)
    kin = declutter_kinematics(cell)
    g = cell.gripper
    tool: ToolGeometry = (
        SsgToolGeometry(g) if isinstance(g, SoftScoopGripperSpec) else ParallelJawToolGeometry(g)
    )
    collision = CollisionChecker(kin, cell_obstacles([], [cell.bin]), tool, cell.arm.home_q_rad)
    ft = SimForceTorque(world)
    arm = SimArm(world, kin, collision, cell.safety, ft)
    hand: ScoopHand | Gripper = (
        SimScoopHand(world, g, world.idx)
        if isinstance(g, SoftScoopGripperSpec)
        else SimParallelJaw(world, g, world.idx)
    )
    camera = SimDepthCamera(world, cell.depth_camera, seed=seed)
    return DeclutterSimCell(world, arm, hand, camera, ft, kin)
