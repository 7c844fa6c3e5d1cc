"""The simulated decluttering cell (thesis ch. 5): a table with the square workspace, the arm
with a wrist F/T and its gripper (the Soft ScoopGripper or a parallel jaw), a bin beside the
workspace and the clutter: objects of an objects file as rigid bodies with their masses.

Scenes are placed as VPG places them: each object dropped from above at a random pose in the
workspace (a training scene), or put at the poses of a test-case file. The world's own view
of where objects are serves only the experimenter (which scene comes next, what the metrics
count); the policy sees the camera's heightmap alone."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.planners.declutter.cell_spec import DeclutterCellSpec
from scoopcell.planners.grippers.parallel_jaw import ParallelJawSpec
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
from scoopcell.planners.objects import GraspObject
from scoopcell.planners.robot_models import load_arm_model
from scoopcell.sim_cell.furniture import add_container, add_table, make_compliant
from scoopcell.sim_cell.grippers import parallel_jaw_model, ssg_designed_scoop, ssg_model
from scoopcell.sim_cell.grippers.dsg_model import GripperUrdfParts
from scoopcell.sim_cell.object_bodies import COLLISION_MARGIN_M, create_object_body
from scoopcell.sim_cell.physics_world import BodyNames, PhysicsWorld, body_names, load_fixed_robot
from scoopcell.sim_cell.robot_assembly import FLANGE_JOINT, build_arm_with_gripper_urdf, generator_key


@dataclass(frozen=True)
class DeclutterRobotIndices:
    """PyBullet joint and link indices of the arm-with-gripper body. The SSG's fields are
    empty on a parallel jaw and the parallel jaw's on an SSG."""

    arm_joints: tuple[int, ...]
    arm_max_force_nm: tuple[float, ...]
    flange_joint: int
    tcp_link: int
    hand_links: tuple[int, ...]  # every link of the gripper
    dovetail_joints: tuple[int, int] = (-1, -1)
    flex_joints_r: tuple[int, ...] = ()
    flex_joints_l: tuple[int, ...] = ()
    scoop_joint: int = -1
    finger_joints: tuple[int, int] = (-1, -1)


@dataclass(frozen=True)
class _GripperKind:
    """How one gripper model is built and indexed."""

    parts: Callable[[Path], GripperUrdfParts]
    key: str
    tcp_link: str
    prefix: str
    joints: Callable[[BodyNames], dict[str, object]]


def _ssg_kind(g: SoftScoopGripperSpec) -> _GripperKind:
    def joints(n: BodyNames) -> dict[str, object]:
        j = n.joints
        return {
            "dovetail_joints": (j[ssg_model.DOVETAIL_JOINTS[0]], j[ssg_model.DOVETAIL_JOINTS[1]]),
            "flex_joints_r": tuple(j[x] for x in ssg_model.flexion_joints("r", g)),
            "flex_joints_l": tuple(j[x] for x in ssg_model.flexion_joints("l", g)),
            "scoop_joint": j[ssg_model.SCOOP_JOINT],
        }

    return _GripperKind(
        lambda d: ssg_model.ssg_urdf_parts(g, d),
        g.model_dump_json() + generator_key(ssg_model) + generator_key(ssg_designed_scoop),
        ssg_model.TCP_LINK,
        "ssg_",
        joints,
    )


def _parallel_jaw_kind(g: ParallelJawSpec) -> _GripperKind:
    def joints(n: BodyNames) -> dict[str, object]:
        j = n.joints
        return {
            "finger_joints": (j[parallel_jaw_model.FINGER_JOINTS[0]], j[parallel_jaw_model.FINGER_JOINTS[1]])
        }

    return _GripperKind(
        lambda d: parallel_jaw_model.parallel_jaw_urdf_parts(g, d),
        g.model_dump_json() + generator_key(parallel_jaw_model),
        parallel_jaw_model.TCP_LINK,
        "pj_",
        joints,
    )


def _gripper_kind(cell: DeclutterCellSpec) -> _GripperKind:
    g = cell.gripper
    return _ssg_kind(g) if isinstance(g, SoftScoopGripperSpec) else _parallel_jaw_kind(g)


@dataclass
class SceneObject:
    """An object in the world: its body id and description."""

    body: int
    obj: GraspObject


class DeclutterWorld(PhysicsWorld):
    """A seeded PyBullet decluttering cell built from a ``DeclutterCellSpec``."""

    idx: DeclutterRobotIndices

    def __init__(
        self, cell: DeclutterCellSpec, seed: int = 0, gui: bool = False, cache_dir: Path | None = None
    ) -> None:
        super().__init__(cell.sim, seed=seed, gui=gui)
        self.cell = cell
        self.cache_dir = cache_dir or Path.cwd() / ".cache" / "models"
        bc = self.bc
        self.table = add_table(bc, lateral_friction=cell.table_friction, thickness_m=0.3)
        make_compliant(
            bc, self.table, cell.table_friction, cell.surface_stiffness_n_m, cell.surface_damping_n_s_m
        )
        self.bin = add_container(bc, cell.bin)
        self.arm_model = load_arm_model(cell.arm.model)
        kind = _gripper_kind(cell)
        urdf = build_arm_with_gripper_urdf(
            self.arm_model, cell.gripper.model, kind.key, kind.parts, self.cache_dir
        )
        self.robot = load_fixed_robot(bc, urdf, cell.arm.base_pose)
        names = body_names(bc, self.robot)
        self.idx = DeclutterRobotIndices(
            arm_joints=tuple(names.joints[n] for n in self.arm_model.joint_names),
            arm_max_force_nm=tuple(names.max_force_nm[n] for n in self.arm_model.joint_names),
            flange_joint=names.joints[FLANGE_JOINT],
            tcp_link=names.links[kind.tcp_link],
            hand_links=tuple(i for n, i in names.links.items() if n.startswith(kind.prefix)),
            **kind.joints(names),  # type: ignore[arg-type]
        )
        self.objects: list[SceneObject] = []
        self._rng = np.random.default_rng(seed)
        self._reset_arm(np.asarray(cell.arm.home_q_rad))

    def _reset_arm(self, q: np.ndarray) -> None:
        self.set_arm_joints(q)
        bc, idx = self.bc, self.idx
        g = self.cell.gripper
        friction = g.scoop_friction if isinstance(g, SoftScoopGripperSpec) else g.finger_friction
        for link in idx.hand_links:
            bc.changeDynamics(self.robot, link, lateralFriction=friction, collisionMargin=COLLISION_MARGIN_M)
        if isinstance(g, SoftScoopGripperSpec):
            for link in (*idx.flex_joints_r, *idx.flex_joints_l):  # a joint's child link has its index
                bc.changeDynamics(self.robot, link, lateralFriction=g.finger_friction)

    def reset_arm_home(self) -> None:
        """Put the arm back at its home joints at once (the experimenter's hand after a motion
        that found no way home; nothing is held then)."""
        self._reset_arm(np.asarray(self.cell.arm.home_q_rad))

    # -- the clutter ------------------------------------------------------------------
    def add_object(
        self, obj: GraspObject, position_m: np.ndarray, quaternion_xyzw: np.ndarray, friction: float = 0.5
    ) -> SceneObject:
        """A body for ``obj`` with its centre of mass at ``position_m`` (world)."""
        body = create_object_body(
            self.bc,
            obj,
            tuple(float(v) for v in position_m),  # type: ignore[arg-type]
            tuple(float(v) for v in quaternion_xyzw),  # type: ignore[arg-type]
            self.cache_dir,
            friction,
        )
        placed = SceneObject(body, obj)
        self.objects.append(placed)
        return placed

    def drop_objects(
        self,
        objects: list[GraspObject],
        rng: np.random.Generator,
        drop_height_m: float = 0.15,
        area_fraction: float = 0.8,
    ) -> None:
        """VPG's training scene: each object released above a uniformly random point of the
        central ``area_fraction`` of the workspace's side at a random orientation, one after
        another, each let to settle for 0.4 s; the last ones settle 1 s."""
        ws = self.cell.workspace
        half = area_fraction * ws.size_m / 2
        cx, cy = ws.centre_xy_m
        for obj in objects:
            xy = np.array([cx, cy]) + rng.uniform(-half, half, 2)
            q = Rotation.random(random_state=int(rng.integers(2**31))).as_quat()
            self.add_object(obj, np.array([xy[0], xy[1], drop_height_m]), q)
            self.advance(0.4)
        self.advance(1.0)

    def object_position(self, placed: SceneObject) -> np.ndarray:
        """World position of an object's centre of mass (m)."""
        return np.asarray(self.bc.getBasePositionAndOrientation(placed.body)[0], dtype=float)

    def object_pose(self, placed: SceneObject) -> tuple[np.ndarray, np.ndarray]:
        """An object's position (m) and quaternion (x, y, z, w) in the world."""
        p, q = self.bc.getBasePositionAndOrientation(placed.body)
        return np.asarray(p, dtype=float), np.asarray(q, dtype=float)

    def in_workspace(self, placed: SceneObject, margin_m: float = 0.02) -> bool:
        """Whether the object's centre is over the workspace (with ``margin_m``) and on the table."""
        ws = self.cell.workspace
        p = self.object_position(placed)
        half = ws.size_m / 2 + margin_m
        return (
            abs(p[0] - ws.centre_xy_m[0]) <= half
            and abs(p[1] - ws.centre_xy_m[1]) <= half
            and -0.02 < p[2] < 0.3
        )

    def in_bin(self, placed: SceneObject) -> bool:
        """Whether the object rests inside the bin (its centre over the bin's floor, below the rim)."""
        b = self.cell.bin
        p = self.object_position(placed)
        c = np.asarray(b.pose.xyz_m)
        sx, sy = b.inner_size_m or (0.0, 0.0)
        return (
            abs(p[0] - c[0]) <= sx / 2 and abs(p[1] - c[1]) <= sy / 2 and p[2] < c[2] + b.wall_height_m + 0.05
        )

    def touching_hand(self, placed: SceneObject) -> bool:
        """Whether the object touches any part of the gripper now."""
        return any(c[3] in self.idx.hand_links for c in self.bc.getContactPoints(self.robot, placed.body))

    def touching_world(self, placed: SceneObject) -> bool:
        """Whether the object touches the table or the bin."""
        return bool(
            self.bc.getContactPoints(placed.body, self.table)
            or self.bc.getContactPoints(placed.body, self.bin)
        )

    def held(self, placed: SceneObject, tcp_m: np.ndarray) -> bool:
        """The physics' verdict: the object touches the hand and nothing but the hand or other
        objects, its centre within 20 cm of the TCP and 3 cm above the table."""
        p = self.object_position(placed)
        return (
            self.touching_hand(placed)
            and not self.touching_world(placed)
            and float(np.linalg.norm(p - tcp_m)) < 0.2
            and p[2] > 0.03
        )

    def remove_object(self, placed: SceneObject) -> None:
        """Take an object out of the world (it landed in the bin or left the table)."""
        self.bc.removeBody(placed.body)
        self.objects.remove(placed)

    def clear_objects(self) -> None:
        """Take every object out (a new scene follows)."""
        for o in list(self.objects):
            self.remove_object(o)
