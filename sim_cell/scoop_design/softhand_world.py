"""The simulated SoftHand bench (thesis ch. 6.3.3): an arm with the simplified Pisa/IIT SoftHand
on its flange — with a designed scoop on its palm or without one — on the grasp bench of
``sim_cell.grasp_bench`` (table, wall, drop-off box, grasp objects)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from scoopcell.planners.grippers.scoop_part import ScoopParams
from scoopcell.planners.robot_models import load_arm_model
from scoopcell.planners.scoop_design.bench_spec import SoftHandCellSpec
from scoopcell.sim_cell.grasp_bench import GraspBenchWorld
from scoopcell.sim_cell.grippers import scoop_part, soft_hand_model
from scoopcell.sim_cell.grippers.soft_hand_backend import SoftHandJoints
from scoopcell.sim_cell.object_bodies import COLLISION_MARGIN_M
from scoopcell.sim_cell.physics_world import body_names, load_fixed_robot
from scoopcell.sim_cell.robot_assembly import FLANGE_JOINT, build_arm_with_gripper_urdf, generator_key


@dataclass(frozen=True)
class SoftHandRobotIndices:
    """PyBullet joint and link indices of the arm-with-SoftHand body (an ``ArmIndices``)."""

    arm_joints: tuple[int, ...]
    arm_max_force_nm: tuple[float, ...]
    flange_joint: int
    tcp_link: int  # the palm (H)
    hand: SoftHandJoints
    digit_links: tuple[int, ...]
    scoop_link: int | None


class SoftHandWorld(GraspBenchWorld):
    """A seeded PyBullet SoftHand bench built from a ``SoftHandCellSpec`` and an optional scoop
    (x̂, ``ScoopParams``) on the palm."""

    def __init__(
        self,
        cell: SoftHandCellSpec,
        scoop: ScoopParams | None = None,
        seed: int = 0,
        gui: bool = False,
        cache_dir: Path | None = None,
    ) -> None:
        super().__init__(cell, seed=seed, gui=gui, cache_dir=cache_dir)
        self.cell = cell
        self.scoop = scoop
        self.arm_model = load_arm_model(cell.arm.model)
        key = cell.gripper.model_dump_json() + repr(scoop)
        urdf = build_arm_with_gripper_urdf(
            self.arm_model,
            "softhand",
            key + generator_key(soft_hand_model) + generator_key(scoop_part),
            lambda mesh_dir: soft_hand_model.soft_hand_urdf_parts(cell.gripper, scoop, mesh_dir),
            self.cache_dir,
        )
        self.robot = load_fixed_robot(self.bc, urdf, cell.arm.base_pose)
        self.idx: SoftHandRobotIndices = self._index_robot()
        self._contact_settings()
        self.set_arm_joints(np.asarray(cell.arm.home_q_rad))

    def _index_robot(self) -> SoftHandRobotIndices:
        names = body_names(self.bc, self.robot)
        g = self.cell.gripper
        digits = tuple(names.links[n] for d in g.digits for n in soft_hand_model.phalanx_link_names(d))
        return SoftHandRobotIndices(
            arm_joints=tuple(names.joints[n] for n in self.arm_model.joint_names),
            arm_max_force_nm=tuple(names.max_force_nm[n] for n in self.arm_model.joint_names),
            flange_joint=names.joints[FLANGE_JOINT],
            tcp_link=names.links[soft_hand_model.PALM_LINK],
            hand=SoftHandJoints.find(self.bc, self.robot, g),
            digit_links=digits,
            scoop_link=names.links.get(f"{soft_hand_model.SCOOP_PREFIX}_plate"),
        )

    def _contact_settings(self) -> None:
        """The digits' and the scoop's friction, anchored contacts (as the SSG bench's: a held
        object stays where static friction holds it), a thin collision margin on the scoop's
        wedge (Bullet's default 1 mm would round its 0.5 mm edge)."""
        bc, idx, g = self.bc, self.idx, self.cell.gripper
        for link in (*idx.digit_links, idx.tcp_link):
            bc.changeDynamics(self.robot, link, lateralFriction=g.friction, frictionAnchor=1)
        if idx.scoop_link is not None:
            bc.changeDynamics(
                self.robot,
                idx.scoop_link,
                lateralFriction=self.cell.scoop_friction,
                frictionAnchor=1,
                collisionMargin=COLLISION_MARGIN_M,
            )

    def hand_parts(self) -> dict[str, tuple[int, ...]]:
        """The hand's links by part: ``scoop`` (if mounted), ``finger`` (every phalanx), ``palm``."""
        parts = {"finger": self.idx.digit_links, "palm": (self.idx.tcp_link,)}
        if self.idx.scoop_link is not None:
            parts["scoop"] = (self.idx.scoop_link,)
        return parts
