"""The simulated Soft ScoopGripper bench (thesis ch. 3): the arm with the SSG on its flange on
the grasp bench of ``sim_cell.grasp_bench`` (table, wall, drop-off box, grasp objects)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from scoopcell.planners.robot_models import load_arm_model
from scoopcell.planners.scoop_grasp.bench_spec import SsgCellSpec
from scoopcell.sim_cell.grasp_bench import GraspBenchWorld, PlacedObject
from scoopcell.sim_cell.grippers import ssg_designed_scoop, ssg_model
from scoopcell.sim_cell.grippers.ssg_designed_scoop import tile_contact_stiffness, tile_names
from scoopcell.sim_cell.object_bodies import COLLISION_MARGIN_M
from scoopcell.sim_cell.physics_world import body_names, load_fixed_robot
from scoopcell.sim_cell.robot_assembly import FLANGE_JOINT, build_arm_with_gripper_urdf, generator_key


@dataclass(frozen=True)
class SsgRobotIndices:
    """PyBullet joint and link indices of the arm-with-SSG body."""

    arm_joints: tuple[int, ...]
    arm_max_force_nm: tuple[float, ...]
    flange_joint: int
    tcp_link: int
    dovetail_joints: tuple[int, int]
    flex_joints_r: tuple[int, ...]
    flex_joints_l: tuple[int, ...]
    scoop_joint: int
    scoop_link: int
    scoop_tile_links: tuple[int, ...]  # a designed plate's tiles (none for the flat plate)
    palm_link: int
    finger_links: tuple[int, ...]


class SsgWorld(GraspBenchWorld):
    """A seeded PyBullet SSG bench built from an ``SsgCellSpec``."""

    def __init__(
        self, cell: SsgCellSpec, seed: int = 0, gui: bool = False, cache_dir: Path | None = None
    ) -> None:
        super().__init__(cell, seed=seed, gui=gui, cache_dir=cache_dir)
        self.cell = cell
        bc = self.bc
        self.arm_model = load_arm_model(cell.arm.model)
        urdf = build_arm_with_gripper_urdf(
            self.arm_model,
            "ssg",
            cell.gripper.model_dump_json() + generator_key(ssg_model) + generator_key(ssg_designed_scoop),
            lambda mesh_dir: ssg_model.ssg_urdf_parts(cell.gripper, mesh_dir),
            self.cache_dir,
        )
        self.robot = load_fixed_robot(bc, urdf, cell.arm.base_pose)
        self.idx: SsgRobotIndices = self._index_robot()
        self._reset_arm(np.asarray(cell.arm.home_q_rad))

    def _index_robot(self) -> SsgRobotIndices:
        names = body_names(self.bc, self.robot)
        by_joint, by_link, limits = names.joints, names.links, names.max_force_nm
        g = self.cell.gripper
        return SsgRobotIndices(
            arm_joints=tuple(by_joint[n] for n in self.arm_model.joint_names),
            arm_max_force_nm=tuple(limits[n] for n in self.arm_model.joint_names),
            flange_joint=by_joint[FLANGE_JOINT],
            tcp_link=by_link[ssg_model.TCP_LINK],
            dovetail_joints=(by_joint[ssg_model.DOVETAIL_JOINTS[0]], by_joint[ssg_model.DOVETAIL_JOINTS[1]]),
            flex_joints_r=tuple(by_joint[n] for n in ssg_model.flexion_joints("r", g)),
            flex_joints_l=tuple(by_joint[n] for n in ssg_model.flexion_joints("l", g)),
            scoop_joint=by_joint[ssg_model.SCOOP_JOINT],
            scoop_link=by_link[ssg_model.SCOOP_LINK],
            scoop_tile_links=tuple(by_link[n] for n in self._tile_stiffness()),
            palm_link=by_link[ssg_model.PALM_LINK],
            finger_links=tuple(
                by_link[n] for side in ssg_model.FINGER_SIDES for n in ssg_model.phalanx_links(side, g)
            ),
        )

    def _reset_arm(self, q: np.ndarray) -> None:
        self.set_arm_joints(q)
        bc, idx = self.bc, self.idx
        g = self.cell.gripper
        # Bullet pads convex meshes with a 1 mm collision margin, which would round the
        # scoop's 0.2 mm wedge tip into a 2 mm bumper; the scoop and the objects get 0.1 mm.
        bc.changeDynamics(
            self.robot, idx.scoop_link, lateralFriction=g.scoop_friction, collisionMargin=COLLISION_MARGIN_M
        )
        for link in idx.finger_links:
            bc.changeDynamics(self.robot, link, lateralFriction=g.finger_friction)
        # Friction anchors: Bullet keeps each contact's friction anchored where it began instead
        # of re-anchoring it every step. Without them a pinched object drifted out of the hand
        # well inside its friction cone (a 118 g mug held at about 10 N by finger and scoop,
        # 1.2 N of weight, slid out during the lift); anchored, the Coulomb limit still holds
        # (an object slips once |f_t| > mu f_n). Exp. 1 went 96 -> 101/110 and Exp. 2 81 -> 88/198
        # with this alone (README, the scoop grasp's figures).
        for link in (*idx.finger_links, idx.scoop_link, idx.palm_link, *idx.scoop_tile_links):
            bc.changeDynamics(self.robot, link, frictionAnchor=1)
        for link, k_n_m in zip(idx.scoop_tile_links, self._tile_stiffness().values(), strict=True):
            bc.changeDynamics(
                self.robot, link, lateralFriction=g.scoop_friction, collisionMargin=COLLISION_MARGIN_M
            )
            # a tile as stiff as the design's finite elements say; the hinge strip rigid
            if k_n_m is not None:
                stiffness, damping = tile_contact_stiffness(k_n_m)
                bc.changeDynamics(self.robot, link, contactStiffness=stiffness, contactDamping=damping)
            # The table is a compliant mat per contact point (see the README): a dozen tiles' boxes
            # on it would hold the plate up with fifty points where the flat plate's hull has a
            # few, and the wedge would no longer press in under the food's edge. The plate meets
            # the table with its tip, as the flat one does.
            bc.setCollisionFilterPair(self.robot, self.table, link, -1, 0)

    def _tile_stiffness(self) -> dict[str, float | None]:
        """A designed scoop's tile links and their stiffness (N/m); empty for the flat plate."""
        g = self.cell.gripper
        return {} if g.scoop_design is None else tile_names(g.scoop_design, g)

    @property
    def scoop_links(self) -> tuple[int, ...]:
        """The links of the scoop plate: the scoop link and a designed plate's tiles."""
        return (self.idx.scoop_link, *self.idx.scoop_tile_links)

    def hand_parts(self) -> dict[str, tuple[int, ...]]:
        """The SSG's links by part: its scoop (and a designed plate's tiles), fingers, palm."""
        return {"scoop": self.scoop_links, "finger": self.idx.finger_links, "palm": (self.idx.palm_link,)}


__all__ = ["PlacedObject", "SsgRobotIndices", "SsgWorld"]
