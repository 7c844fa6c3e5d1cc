"""Static bodies of the cell: the table, boxes (shelves, pedestal) and food containers.

Every function takes the physics client it builds in; nothing here holds global state.
Containers are compounds of boxes, so that their walls have exact, margin-free faces.
"""

from __future__ import annotations

from pybullet_utils.bullet_client import BulletClient
from scipy.spatial.transform import Rotation

from planners.cell_geometry import container_boxes
from planners.cell_spec import BoxObstacleSpec, ContainerSpec

TABLE_SIZE_M = (1.6, 1.8, 0.04)


def _quat(rpy: tuple[float, float, float]) -> list[float]:
    return list(Rotation.from_euler("xyz", rpy).as_quat())


def add_table(bc: BulletClient, lateral_friction: float = 0.5, thickness_m: float = TABLE_SIZE_M[2]) -> int:
    """A table whose top is the plane z = 0 of the world frame (a thick slab under a soft
    top keeps what is pressed into it from tunnelling through)."""
    half = [TABLE_SIZE_M[0] / 2, TABLE_SIZE_M[1] / 2, thickness_m / 2]
    col = bc.createCollisionShape(bc.GEOM_BOX, halfExtents=half)
    vis = bc.createVisualShape(bc.GEOM_BOX, halfExtents=half, rgbaColor=[0.75, 0.7, 0.6, 1])
    body = bc.createMultiBody(0, col, vis, basePosition=[0.2, 0.0, -half[2]])
    bc.changeDynamics(body, -1, lateralFriction=lateral_friction)
    return body


def add_box_obstacle(bc: BulletClient, spec: BoxObstacleSpec) -> int:
    """A static box (shelf board, pedestal) at its centre pose."""
    half = [s / 2 for s in spec.size_m]
    col = bc.createCollisionShape(bc.GEOM_BOX, halfExtents=half)
    vis = bc.createVisualShape(bc.GEOM_BOX, halfExtents=half, rgbaColor=list(spec.rgba))
    return bc.createMultiBody(
        0, col, vis, basePosition=list(spec.pose.xyz_m), baseOrientation=spec.pose.quaternion_xyzw()
    )


def add_container(bc: BulletClient, spec: ContainerSpec) -> int:
    """Build a container as one static compound body; returns its body id."""
    boxes = container_boxes(spec)
    T = spec.pose.matrix()
    R = Rotation.from_matrix(T[:3, :3])
    half = [b[0].tolist() for b in boxes]
    pos = [b[1].tolist() for b in boxes]
    orn = [b[2].tolist() for b in boxes]
    n = len(boxes)
    col = bc.createCollisionShapeArray(
        [bc.GEOM_BOX] * n, halfExtents=half, collisionFramePositions=pos, collisionFrameOrientations=orn
    )
    vis = bc.createVisualShapeArray(
        [bc.GEOM_BOX] * n, halfExtents=half, visualFramePositions=pos, visualFrameOrientations=orn
    )
    body = bc.createMultiBody(
        0, col, vis, basePosition=T[:3, 3].tolist(), baseOrientation=R.as_quat().tolist()
    )
    bc.changeDynamics(body, -1, lateralFriction=spec.lateral_friction)
    bc.changeVisualShape(body, -1, rgbaColor=list(spec.rgba))
    return body
