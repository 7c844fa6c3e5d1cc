"""What every simulated grasp bench shares, whatever hand its arm carries: a seeded PyBullet
world with the table, the furniture (the wall) as compliant boxes, the containers, and grasp
objects (an objects file's) as rigid bodies with their masses, and the physics' verdict on
whether the hand holds one. A bench adds its arm and hand and says which links are the hand."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.planners.bench_spec import ArmBenchSpec
from scoopcell.planners.objects import GraspObject
from scoopcell.sim_cell.furniture import add_box_obstacle, add_container, add_table, make_compliant
from scoopcell.sim_cell.object_bodies import create_object_body
from scoopcell.sim_cell.physics_world import PhysicsWorld


@dataclass
class PlacedObject:
    """A grasp object in the world: its body id and its Table 3.3 description."""

    body: int
    obj: GraspObject


class GraspBenchWorld(PhysicsWorld):
    """The bench without its hand (module doc); ``robot`` is the arm-with-hand body a subclass
    loads, ``hand_parts`` names its links by part (``scoop``, ``finger``, ``palm``)."""

    robot: int

    def __init__(
        self, cell: ArmBenchSpec, seed: int = 0, gui: bool = False, cache_dir: Path | None = None
    ) -> None:
        super().__init__(cell.sim, seed=seed, gui=gui)
        self.cache_dir = cache_dir or Path.cwd() / ".cache" / "models"
        bc = self.bc
        self.table = add_table(bc, lateral_friction=cell.table_friction, thickness_m=0.3)
        self.furniture = {f.name: add_box_obstacle(bc, f) for f in cell.furniture}
        for body in (self.table, *self.furniture.values()):  # damped springs, not rigid
            make_compliant(
                bc, body, cell.table_friction, cell.surface_stiffness_n_m, cell.surface_damping_n_s_m
            )
        self.containers = {c.name: add_container(bc, c) for c in cell.containers}
        self.objects: list[PlacedObject] = []

    def hand_parts(self) -> dict[str, tuple[int, ...]]:
        """The hand's links of ``robot`` by part name."""
        raise NotImplementedError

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
        """Which parts of the hand (``hand_parts``) touch the object now."""
        by_link = {link: part for part, links in self.hand_parts().items() for link in links}
        return {by_link[c[3]] for c in self.bc.getContactPoints(self.robot, placed.body) if c[3] in by_link}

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
