"""Static bodies of the cell: the table, boxes (shelves, pedestal) and food containers.

Every function takes the physics client it builds in; nothing here holds global state.
Containers are compounds of boxes, so that their walls have exact, margin-free faces.
"""

from __future__ import annotations

from pybullet_utils.bullet_client import BulletClient
from scipy.spatial.transform import Rotation

from scoopcell.planners.cell_geometry import container_boxes
from scoopcell.planners.specs import BoxObstacleSpec, ContainerSpec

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


def make_compliant(
    bc: BulletClient, body: int, lateral_friction: float, stiffness_n_m: float, damping_n_s_m: float
) -> None:
    """Make a static body's surface a damped spring (a laminate top, a painted board): a rigid
    plate pressed on a rigid surface by a stiff position-controlled arm chatters, and a force
    loop would hold a train of impulses instead of a steady force."""
    bc.changeDynamics(
        body,
        -1,
        lateralFriction=lateral_friction,
        contactStiffness=stiffness_n_m,
        contactDamping=damping_n_s_m,
    )


def add_box_obstacle(bc: BulletClient, spec: BoxObstacleSpec) -> int:
    """A static box (shelf board, pedestal) at its centre pose."""
    half = [s / 2 for s in spec.size_m]
    col = bc.createCollisionShape(bc.GEOM_BOX, halfExtents=half)
    vis = bc.createVisualShape(bc.GEOM_BOX, halfExtents=half, rgbaColor=list(spec.rgba))
    return bc.createMultiBody(
        0, col, vis, basePosition=list(spec.pose.xyz_m), baseOrientation=spec.pose.quaternion_xyzw()
    )


MAX_SHAPES_PER_COMPOUND = 16  # pybullet's createCollisionShapeArray keeps only the first 16


def add_container(bc: BulletClient, spec: ContainerSpec) -> int:
    """Build a container as one static body; returns its body id. Its boxes are split into
    compounds of at most 16 (pybullet silently drops the rest of a larger one: a glass of 20
    wall segments lost a quarter of its wall): the first is the base, the others fixed links."""
    boxes = container_boxes(spec)
    T = spec.pose.matrix()
    R = Rotation.from_matrix(T[:3, :3])
    chunks = [boxes[i : i + MAX_SHAPES_PER_COMPOUND] for i in range(0, len(boxes), MAX_SHAPES_PER_COMPOUND)]
    shapes = []
    for chunk in chunks:
        half = [b[0].tolist() for b in chunk]
        pos = [b[1].tolist() for b in chunk]
        orn = [b[2].tolist() for b in chunk]
        n = len(chunk)
        col = bc.createCollisionShapeArray(
            [bc.GEOM_BOX] * n, halfExtents=half, collisionFramePositions=pos, collisionFrameOrientations=orn
        )
        vis = bc.createVisualShapeArray(
            [bc.GEOM_BOX] * n, halfExtents=half, visualFramePositions=pos, visualFrameOrientations=orn
        )
        shapes.append((col, vis))
    links = shapes[1:]
    k = len(links)
    body = bc.createMultiBody(
        0,
        shapes[0][0],
        shapes[0][1],
        basePosition=T[:3, 3].tolist(),
        baseOrientation=R.as_quat().tolist(),
        linkMasses=[0.0] * k,
        linkCollisionShapeIndices=[c for c, _ in links],
        linkVisualShapeIndices=[v for _, v in links],
        linkPositions=[[0.0, 0.0, 0.0]] * k,
        linkOrientations=[[0.0, 0.0, 0.0, 1.0]] * k,
        linkInertialFramePositions=[[0.0, 0.0, 0.0]] * k,
        linkInertialFrameOrientations=[[0.0, 0.0, 0.0, 1.0]] * k,
        linkParentIndices=[0] * k,
        linkJointTypes=[bc.JOINT_FIXED] * k,
        linkJointAxis=[[0.0, 0.0, 1.0]] * k,
    )
    for link in range(-1, k):
        bc.changeDynamics(body, link, lateralFriction=spec.lateral_friction)
        bc.changeVisualShape(body, link, rgbaColor=list(spec.rgba))
    return body
