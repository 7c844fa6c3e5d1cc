"""Collision checking of arm configurations and planned paths against a cell's static
obstacles, with pinocchio's geometry model and the coal library.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import coal
import numpy as np
import pinocchio as pin

from planners.cell_geometry import container_boxes
from planners.grippers.dsg import DoubleScoopGripperSpec, finger_half_width_m, finger_profile_m
from planners.kinematics import ArmKinematics, se3_from_matrix
from planners.trajectory import JointTrajectory
from planners.tray.cell_spec import CellSpec

SCOOP_FLOOR_CLEARANCE_M = 0.004


class CollisionError(ValueError):
    """A configuration or path would collide; the message names the link and the obstacle."""


@dataclass(frozen=True)
class Contact:
    """One colliding pair: a robot geometry and an obstacle."""

    robot_part: str
    obstacle: str


class CollisionChecker:
    """Answers whether the arm, at a configuration or along a path, hits the static cell."""

    def __init__(self, kin: ArmKinematics, cell: CellSpec) -> None:
        self.kin = kin
        model = kin.model
        arm = kin.arm
        self.geom = pin.buildGeomFromUrdf(
            model, str(arm.urdf_path), pin.COLLISION, package_dirs=[str(d) for d in arm.package_dirs]
        )
        robot_ids = list(range(self.geom.ngeoms))
        parent_frame = model.frames[model.getFrameId(arm.flange_parent_link)]
        joint = parent_frame.parentJoint
        T_joint_flange = parent_frame.placement.homogeneous @ arm.T_link_flange

        def attach(name: str, shape: coal.CollisionGeometry, T_flange_part: np.ndarray) -> int:
            placement = se3_from_matrix(T_joint_flange @ T_flange_part)
            gid = self.geom.addGeometryObject(pin.GeometryObject(name, joint, placement, shape))
            robot_ids.append(gid)
            return gid

        self._attach_gripper(attach, cell.gripper)

        T_base_world = np.linalg.inv(kin.T_world_base)
        self._obstacle_names: dict[int, str] = {}
        universe = 0
        for box in cell.furniture:
            Tw = box.pose.matrix()
            gid = self.geom.addGeometryObject(
                pin.GeometryObject(
                    f"{box.name}", universe, se3_from_matrix(T_base_world @ Tw), coal.Box(*box.size_m)
                )
            )
            self._obstacle_names[gid] = box.name
        for c in cell.containers:
            Tc = c.pose.matrix()
            for i, (half, centre, quat) in enumerate(container_boxes(c)):
                Tp = np.eye(4)
                Tp[:3, :3] = pin.Quaternion(quat[3], quat[0], quat[1], quat[2]).toRotationMatrix()
                Tp[:3, 3] = centre
                gid = self.geom.addGeometryObject(
                    pin.GeometryObject(
                        f"{c.name}#{i}",
                        universe,
                        se3_from_matrix(T_base_world @ Tc @ Tp),
                        coal.Box(*(2 * half)),
                    )
                )
                self._obstacle_names[gid] = c.name
        # The table top (z = 0 in the world), as a thin slab.
        Tt = np.eye(4)
        Tt[2, 3] = -0.01
        gid = self.geom.addGeometryObject(
            pin.GeometryObject(
                "table", universe, se3_from_matrix(T_base_world @ Tt), coal.Box(4.0, 4.0, 0.02)
            )
        )
        self._obstacle_names[gid] = "table"
        for r in robot_ids:
            for o in self._obstacle_names:
                self.geom.addCollisionPair(pin.CollisionPair(r, o))
        self.gdata = pin.GeometryData(self.geom)
        self._mdata = model.createData()
        # Bounding spheres for a vectorised broad phase before coal's narrow phase.
        radii = []
        for go in self.geom.geometryObjects:
            go.geometry.computeLocalAABB()
            radii.append(go.geometry.aabb_radius)
        self._radius = np.asarray(radii)
        self._centre_local = np.array([go.geometry.aabb_center for go in self.geom.geometryObjects])
        # The arm's base and first link stand on their mount (pedestal, table): those pairs touch
        # at home by construction and are dropped; every other pair is checked.
        home = np.asarray(cell.arm.home_q_rad, dtype=float)
        pin.computeCollisions(model, self._mdata, self.geom, self.gdata, home, False)
        keep = []
        for k, pair in enumerate(self.geom.collisionPairs):
            base_part = self.geom.geometryObjects[pair.first].parentJoint <= 1
            if not (base_part and self.gdata.collisionResults[k].isCollision()):
                keep.append([pair.first, pair.second])
        self._pairs = np.array(keep, dtype=int)
        self._pair_index = {(p.first, p.second): i for i, p in enumerate(self.geom.collisionPairs)}
        self._robot_ids = np.array(robot_ids, dtype=int)
        # Obstacles never move: their world centres are computed once.
        pin.updateGeometryPlacements(model, self._mdata, self.geom, self.gdata, pin.neutral(model))
        self._centres = np.array(
            [m.rotation @ c + m.translation for m, c in zip(self.gdata.oMg, self._centre_local, strict=True)]
        )

    gripper_prefix = "dsg_"  # the names of the gripper's geometries start with this

    def _attach_gripper(
        self, attach: Callable[[str, coal.CollisionGeometry, np.ndarray], int], g: DoubleScoopGripperSpec
    ) -> None:
        """Add the Double-Scoop Gripper's pipe, palm and finger envelope (flange frame)."""
        T = np.eye(4)
        T[2, 3] = g.pipe_length_m / 2
        attach("dsg_pipe", coal.Cylinder(g.pipe_radius_m, g.pipe_length_m), T.copy())
        T[2, 3] = g.pipe_length_m + g.palm_thickness_m / 2
        attach(
            "dsg_palm",
            coal.Box(2 * g.pivot_offset_m + 0.03, g.scoop_width_m + 0.02, g.palm_thickness_m),
            T.copy(),
        )
        T[2, 3] = g.pipe_length_m + g.palm_thickness_m + g.finger_drop_m  # the TCP
        self._fingers_id = attach("dsg_fingers", self._finger_envelope(g, 0.0), T.copy())
        self._gripper = g

    @staticmethod
    def _finger_envelope(g: DoubleScoopGripperSpec, open_rad: float) -> coal.Convex:
        """The convex hull of both fingers opened by ``open_rad`` (their outlines from
        ``finger_profile_m`` across the scoop width), in the TCP frame (z toward the palm is
        −z). Nothing of it lies lower than ``SCOOP_FLOOR_CLEARANCE_M`` above the tips, so
        scoops resting on a container floor do not count as a collision."""
        prof = finger_profile_m(g, open_rad)
        floor = prof[1, 1] + SCOOP_FLOOR_CLEARANCE_M
        half_y = finger_half_width_m(g)
        pts = [
            (side * x, y, -max(h, floor)) for side in (-1.0, 1.0) for x, h in prof for y in (-half_y, half_y)
        ]
        vertices = coal.StdVec_Vec3s()
        for v in pts:
            vertices.append(np.asarray(v, dtype=float))
        hull = coal.Convex.convexHull(vertices, False, "Qt")
        hull.computeLocalAABB()
        return hull

    def set_finger_angle(self, open_rad: float) -> None:
        """Size the fingers' envelope for the gripper's current opening (rad)."""
        hull = self._finger_envelope(self._gripper, max(open_rad, 0.0))
        self.geom.geometryObjects[self._fingers_id].geometry = hull
        self._radius[self._fingers_id] = hull.aabb_radius
        self._centre_local[self._fingers_id] = hull.aabb_center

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
