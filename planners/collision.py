"""Collision checking of arm configurations and planned paths against a cell's static
obstacles, with pinocchio's geometry model and the coal library. The checker takes the tool's
geometry (a gripper's ``ToolGeometry``) and the obstacles as data: it knows no gripper and no cell.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol

import coal
import numpy as np
import pinocchio as pin

from scoopcell.planners.cell_geometry import container_boxes
from scoopcell.planners.kinematics import ArmKinematics, se3_from_matrix
from scoopcell.planners.specs import BoxObstacleSpec, ContainerSpec
from scoopcell.planners.trajectory import JointTrajectory


class CollisionError(ValueError):
    """A configuration or path would collide; the message names the link and the obstacle."""


@dataclass(frozen=True)
class Contact:
    """One colliding pair: a robot geometry and an obstacle."""

    robot_part: str
    obstacle: str


@dataclass(frozen=True)
class Obstacle:
    """A static box of the cell: its name, pose ``T_world_obstacle`` and full size (m)."""

    name: str
    T_world_obstacle: np.ndarray
    size_m: tuple[float, float, float]


@dataclass(frozen=True)
class ToolPart:
    """One collision shape of the tool, at ``T_flange_part`` in the flange frame (m)."""

    name: str
    shape: coal.CollisionGeometry
    T_flange_part: np.ndarray


class ToolGeometry(Protocol):
    """A gripper's collision shapes on the flange. Every part's name starts with ``prefix``;
    ``resized_part(open_rad)`` is the part whose shape follows the opening, with its shape
    at that opening (None when no part changes)."""

    @property
    def prefix(self) -> str: ...

    def parts(self) -> list[ToolPart]: ...

    def resized_part(self, open_rad: float) -> tuple[str, coal.CollisionGeometry] | None: ...


def cell_obstacles(
    furniture: Sequence[BoxObstacleSpec], containers: Sequence[ContainerSpec]
) -> list[Obstacle]:
    """The static boxes of a cell (world frame): its furniture, each container's floor and wall
    segments (named after the container), and the table top (z = 0) as a thin slab."""
    out = [Obstacle(b.name, b.pose.matrix(), _xyz(b.size_m)) for b in furniture]
    for c in containers:
        Tc = c.pose.matrix()
        for half, centre, quat in container_boxes(c):
            Tp = np.eye(4)
            Tp[:3, :3] = pin.Quaternion(quat[3], quat[0], quat[1], quat[2]).toRotationMatrix()
            Tp[:3, 3] = centre
            out.append(Obstacle(c.name, Tc @ Tp, _xyz(2 * np.asarray(half))))
    T_table = np.eye(4)
    T_table[2, 3] = -0.01
    out.append(Obstacle("table", T_table, (4.0, 4.0, 0.02)))
    return out


def _xyz(v: Sequence[float] | np.ndarray) -> tuple[float, float, float]:
    return float(v[0]), float(v[1]), float(v[2])


class CollisionChecker:
    """Answers whether the arm, at a configuration or along a path, hits the static cell."""

    def __init__(
        self,
        kin: ArmKinematics,
        obstacles: Sequence[Obstacle],
        tool: ToolGeometry,
        home_q_rad: Sequence[float],
    ) -> None:
        """``home_q_rad``: a configuration at which the arm's base parts touching their mount
        (pedestal, table) is by construction; those pairs are never checked."""
        self.kin = kin
        self.tool = tool
        arm = kin.arm
        self.geom = pin.buildGeomFromUrdf(
            kin.model, str(arm.urdf_path), pin.COLLISION, package_dirs=[str(d) for d in arm.package_dirs]
        )
        robot_ids = list(range(self.geom.ngeoms)) + self._attach_tool(tool)
        self._obstacle_names = self._add_obstacles(obstacles)
        for r in robot_ids:
            for o in self._obstacle_names:
                self.geom.addCollisionPair(pin.CollisionPair(r, o))
        self.gdata = pin.GeometryData(self.geom)
        self._mdata = kin.model.createData()
        # Bounding spheres for a vectorised broad phase before coal's narrow phase.
        for go in self.geom.geometryObjects:
            go.geometry.computeLocalAABB()
        self._radius = np.asarray([go.geometry.aabb_radius for go in self.geom.geometryObjects])
        self._centre_local = np.array([go.geometry.aabb_center for go in self.geom.geometryObjects])
        self._pairs = self._pairs_to_check(np.asarray(home_q_rad, dtype=float))
        self._pair_index = {(p.first, p.second): i for i, p in enumerate(self.geom.collisionPairs)}
        self._robot_ids = np.array(robot_ids, dtype=int)
        # Obstacles never move: their world centres are computed once.
        pin.updateGeometryPlacements(kin.model, self._mdata, self.geom, self.gdata, pin.neutral(kin.model))
        self._centres = np.array(
            [m.rotation @ c + m.translation for m, c in zip(self.gdata.oMg, self._centre_local, strict=True)]
        )

    @property
    def gripper_prefix(self) -> str:
        """The start of every tool part's name."""
        return self.tool.prefix

    def _attach_tool(self, tool: ToolGeometry) -> list[int]:
        """Add the tool's parts to the flange's parent joint; their geometry ids."""
        model, arm = self.kin.model, self.kin.arm
        parent_frame = model.frames[model.getFrameId(arm.flange_parent_link)]
        T_joint_flange = parent_frame.placement.homogeneous @ arm.T_link_flange
        self._part_ids: dict[str, int] = {}
        for part in tool.parts():
            placement = se3_from_matrix(T_joint_flange @ part.T_flange_part)
            gid = self.geom.addGeometryObject(
                pin.GeometryObject(part.name, parent_frame.parentJoint, placement, part.shape)
            )
            self._part_ids[part.name] = gid
        return list(self._part_ids.values())

    def _add_obstacles(self, obstacles: Sequence[Obstacle]) -> dict[int, str]:
        """Add the obstacles (in the arm's base frame); geometry id → obstacle name."""
        T_base_world = np.linalg.inv(self.kin.T_world_base)
        names: dict[int, str] = {}
        for i, ob in enumerate(obstacles):
            gid = self.geom.addGeometryObject(
                pin.GeometryObject(
                    f"{ob.name}#{i}",
                    0,
                    se3_from_matrix(T_base_world @ ob.T_world_obstacle),
                    coal.Box(*ob.size_m),
                )
            )
            names[gid] = ob.name
        return names

    def _pairs_to_check(self, home_q_rad: np.ndarray) -> np.ndarray:
        """Every robot–obstacle pair but those of the arm's base and first link that touch
        their mount at home."""
        pin.computeCollisions(self.kin.model, self._mdata, self.geom, self.gdata, home_q_rad, False)
        keep = []
        for k, pair in enumerate(self.geom.collisionPairs):
            base_part = self.geom.geometryObjects[pair.first].parentJoint <= 1
            if not (base_part and self.gdata.collisionResults[k].isCollision()):
                keep.append([pair.first, pair.second])
        return np.array(keep, dtype=int)

    def set_finger_angle(self, open_rad: float) -> None:
        """Size the tool's opening-dependent part for the gripper's current opening (rad)."""
        resized = self.tool.resized_part(open_rad)
        if resized is None:
            return
        name, shape = resized
        gid = self._part_ids[name]
        shape.computeLocalAABB()
        self.geom.geometryObjects[gid].geometry = shape
        self._radius[gid] = shape.aabb_radius
        self._centre_local[gid] = shape.aabb_center

    def contacts(self, q_rad: np.ndarray, allow: frozenset[str] = frozenset()) -> list[Contact]:
        """Every robot–obstacle pair in collision at ``q_rad``, except obstacles named in ``allow``."""
        pin.updateGeometryPlacements(
            self.kin.model, self._mdata, self.geom, self.gdata, np.asarray(q_rad, dtype=float)
        )
        centres = self._centres
        oMg = self.gdata.oMg
        for r in self._robot_ids:
            m = oMg[int(r)]
            centres[r] = m.rotation @ self._centre_local[r] + m.translation
        a, b = self._pairs[:, 0], self._pairs[:, 1]
        near = np.linalg.norm(centres[a] - centres[b], axis=1) <= self._radius[a] + self._radius[b]
        out = []
        for k in np.flatnonzero(near):
            oname = self._obstacle_names[int(b[k])]
            if oname in allow:
                continue
            if pin.computeCollision(self.geom, self.gdata, self._pair_index[(int(a[k]), int(b[k]))]):
                out.append(Contact(self.geom.geometryObjects[int(a[k])].name, oname))
        return out

    def check_configuration(self, q_rad: np.ndarray, allow: frozenset[str] = frozenset()) -> None:
        """Raise CollisionError naming the first colliding pair at ``q_rad``."""
        hits = self.contacts(q_rad, allow)
        if hits:
            h = hits[0]
            raise CollisionError(
                f"{h.robot_part} would hit {h.obstacle} at q = {np.round(q_rad, 3).tolist()} rad"
            )

    def check_path(
        self, traj: JointTrajectory, allow: frozenset[str] = frozenset(), max_step_rad: float = 0.05
    ) -> None:
        """Raise CollisionError if the path hits an obstacle; sampled so no joint moves more
        than ``max_step_rad`` between checks. Obstacles the gripper's envelope already touches
        at the start (scoops resting in a plate, fingers opened inside a bin) are allowed for
        this path, so the arm can always move away from where it is."""
        q_prev = traj.sample(0.0).q_rad
        allow = allow | {
            c.obstacle for c in self.contacts(q_prev, allow) if c.robot_part.startswith(self.gripper_prefix)
        }
        q_end = traj.sample(traj.duration_s).q_rad
        span = float(np.max(np.abs(q_end - q_prev))) if q_prev.size else 0.0
        n = max(int(np.ceil(span / max_step_rad)) * 2, 2)
        for t in np.linspace(0.0, traj.duration_s, n + 1):
            q = traj.sample(float(t)).q_rad
            hits = self.contacts(q, allow)
            if hits:
                h = hits[0]
                raise CollisionError(
                    f"the planned path hits {h.obstacle} with {h.robot_part} at t = {t:.2f} s"
                )
