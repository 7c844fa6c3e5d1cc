"""The simulated Soft ScoopGripper bench (thesis ch. 3): the arm with the SSG on its flange,
a table with a wall, a drop-off box, and grasp objects (an objects file's) as rigid bodies
with their masses (convex pieces: PyBullet's dynamic meshes are convex)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.planners.objects import GraspObject
from scoopcell.planners.robot_models import load_arm_model
from scoopcell.planners.scoop_grasp.bench_spec import SsgCellSpec
from scoopcell.sim_cell.furniture import add_box_obstacle, add_container, add_table, make_compliant
from scoopcell.sim_cell.grippers import ssg_designed_scoop, ssg_model
from scoopcell.sim_cell.grippers.ssg_designed_scoop import tile_contact_stiffness, tile_names
from scoopcell.sim_cell.object_bodies import COLLISION_MARGIN_M, create_object_body
from scoopcell.sim_cell.physics_world import PhysicsWorld, body_names, load_fixed_robot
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


@dataclass
class PlacedObject:
    """A grasp object in the world: its body id and its Table 3.3 description."""

    body: int
    obj: GraspObject


class SsgWorld(PhysicsWorld):
    """A seeded PyBullet SSG bench built from an ``SsgCellSpec``."""

    def __init__(
        self, cell: SsgCellSpec, seed: int = 0, gui: bool = False, cache_dir: Path | None = None
    ) -> None:
        super().__init__(cell.sim, seed=seed, gui=gui)
        self.cell = cell
        self.cache_dir = cache_dir or Path.cwd() / ".cache" / "models"
        bc = self.bc
        self.table = add_table(bc, lateral_friction=cell.table_friction, thickness_m=0.3)
        self.furniture = {f.name: add_box_obstacle(bc, f) for f in cell.furniture}
        for body in (self.table, *self.furniture.values()):  # damped springs, not rigid
            make_compliant(
                bc, body, cell.table_friction, cell.surface_stiffness_n_m, cell.surface_damping_n_s_m
            )
        self.containers = {c.name: add_container(bc, c) for c in cell.containers}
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
        self.objects: list[PlacedObject] = []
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

    def place_object(
        self,
        obj: GraspObject,
        xy_m: tuple[float, float],
        yaw_rad: float,
        lateral_friction: float = 0.5,
    ) -> PlacedObject:
        """Put ``obj`` resting on the table, its centre of mass above ``xy_m``, turned by
        ``yaw_rad``, with its mass; ``lateral_friction`` unless the object gives its own.
        The body's frame is the object frame moved to its centre of mass; a non-convex object
        collides as its convex pieces (``sim_cell.object_bodies``)."""
        q = Rotation.from_euler("z", yaw_rad).as_quat()
        com = obj.com_m
        body = create_object_body(
            self.bc,
            obj,
            (xy_m[0], xy_m[1], float(com[2]) + 1e-4),
            (float(q[0]), float(q[1]), float(q[2]), float(q[3])),
            self.cache_dir,
            lateral_friction,
        )
        # The object's contacts anchored too (the hand's are, see ``_reset_arm``): on the table
        # and on the hand it holds by static friction without drifting.
        self.bc.changeDynamics(body, -1, frictionAnchor=1)
        placed = PlacedObject(body, obj)
        self.objects.append(placed)
        return placed

    def remove_object(self, placed: PlacedObject) -> None:
        """Take an object out of the world."""
        self.bc.removeBody(placed.body)
        self.objects.remove(placed)

    def object_pose(self, placed: PlacedObject) -> np.ndarray:
        """T_world_object (the mesh frame moved to the centroid), 4x4."""
        p, q = self.bc.getBasePositionAndOrientation(placed.body)
        T = np.eye(4)
        T[:3, :3] = Rotation.from_quat(q).as_matrix()
        T[:3, 3] = p
        return T

    def object_centre(self, placed: PlacedObject) -> np.ndarray:
        """World position of the object's centre of mass (m)."""
        return self.object_pose(placed)[:3, 3]

    def touching_hand(self, placed: PlacedObject) -> set[str]:
        """Which parts of the hand touch the object now: ``scoop``, ``finger``, ``palm``."""
        parts = set()
        for c in self.bc.getContactPoints(self.robot, placed.body):
            link = c[3]
            if link == self.idx.scoop_link or link in self.idx.scoop_tile_links:
                parts.add("scoop")
            elif link in self.idx.finger_links:
                parts.add("finger")
            elif link == self.idx.palm_link:
                parts.add("palm")
        return parts

    def touching_world(self, placed: PlacedObject) -> bool:
        """Whether the object touches the table, a furniture box or a container."""
        others = [self.table, *self.furniture.values(), *self.containers.values()]
        return any(self.bc.getContactPoints(placed.body, b) for b in others)

    def held_in_hand(self, placed: PlacedObject, tcp_m: np.ndarray, floor_z_m: float) -> bool:
        """The physics' verdict on a grasp at the drop-off: the object touches the hand and
        nothing else, its centre within 20 cm of the TCP (``tcp_m``, world) and 5 cm above
        ``floor_z_m`` (the drop-off's floor). Nothing joins object and hand but contacts.

        Pinned on both sides: a metal bowl scooped and carried is held at the drop-off
        (tests/test_scoop_grasp_behavior.py); an object that slid off onto the drop-off's
        floor, or one left on the table, is not (tests/test_judges.py)."""
        c = self.object_centre(placed)
        return (
            not self.touching_world(placed)
            and bool(self.touching_hand(placed))
            and float(np.linalg.norm(c - np.asarray(tcp_m))) < 0.2
            and float(c[2]) > floor_z_m + 0.05
        )
