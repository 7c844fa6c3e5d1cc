"""Food items as rigid bodies with the mass, friction and contact softness of the items file.

Discs (cookies, zucchini slices) and boxes are convex hulls of a rounded-edge profile, so
their edge radius is modelled rather than left to Bullet's shape margins. Softness is Bullet's contact
stiffness and damping: a soft item lets a scoop sink into it a little and damps impacts.
"""

from __future__ import annotations

import math

import numpy as np
import trimesh
from pybullet_utils.bullet_client import BulletClient
from scipy.spatial.transform import Rotation

from scoopcell.planners.tray.cell_spec import ItemSpec


def rounded_disc_vertices(
    radius_m: float, thickness_m: float, edge_radius_m: float, n: int = 32
) -> np.ndarray:
    """Vertices of a disc (axis z, centred at 0) whose rim is rounded by ``edge_radius_m``."""
    e = max(edge_radius_m, 1e-4)
    profile = []
    for k in range(5):
        a = -math.pi / 2 + math.pi * k / 4
        profile.append(
            (radius_m - e + e * math.cos(a), (thickness_m / 2 - e) * np.sign(math.sin(a)) + e * math.sin(a))
        )
    pts = []
    for i in range(n):
        phi = 2 * math.pi * i / n
        for r, z in profile:
            pts.append((r * math.cos(phi), r * math.sin(phi), z))
    return np.array(pts)


def rounded_box_vertices(size_m: tuple[float, float, float], edge_radius_m: float) -> np.ndarray:
    """Vertices of a box (centred at 0) whose edges and corners are rounded by ``edge_radius_m``:
    a small sphere at each corner of the box shrunk by that radius (their convex hull)."""
    e = max(edge_radius_m, 1e-4)
    ball = trimesh.creation.icosphere(subdivisions=1, radius=e).vertices
    inner = np.array(size_m, dtype=float) / 2 - e
    corners = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)]) * inner
    return (corners[:, None, :] + ball[None, :, :]).reshape(-1, 3)


def _collision_shape(bc: BulletClient, spec: ItemSpec) -> tuple[int, int, float]:
    """Collision shape, visual shape, and the resting height of the centre above the floor."""
    rgba = [c / 255.0 for c in spec.colour_rgb] + [1.0]
    if spec.shape == "sphere":
        r = float(spec.radius_m or 0.0)
        return (
            bc.createCollisionShape(bc.GEOM_SPHERE, radius=r),
            bc.createVisualShape(bc.GEOM_SPHERE, radius=r, rgbaColor=rgba),
            r,
        )
    if spec.shape == "cylinder":
        r, L = float(spec.radius_m or 0.0), float(spec.length_m or 0.0)
        # Lying along the item's x axis.
        q = Rotation.from_euler("y", math.pi / 2).as_quat().tolist()
        col = bc.createCollisionShape(bc.GEOM_CYLINDER, radius=r, height=L, collisionFrameOrientation=q)
        vis = bc.createVisualShape(
            bc.GEOM_CYLINDER, radius=r, length=L, visualFrameOrientation=q, rgbaColor=rgba
        )
        return col, vis, r
    if spec.shape == "disc":
        r, t = float(spec.radius_m or 0.0), float(spec.thickness_m or 0.0)
        verts = rounded_disc_vertices(r, t, spec.edge_rounding_m).tolist()
        col = bc.createCollisionShape(bc.GEOM_MESH, vertices=verts)
        vis = bc.createVisualShape(bc.GEOM_CYLINDER, radius=r, length=t, rgbaColor=rgba)
        return col, vis, t / 2
    sx, sy, sz = spec.size_m or (0.0, 0.0, 0.0)
    half = [sx / 2, sy / 2, sz / 2]
    if spec.edge_rounding_m > 0:
        verts = rounded_box_vertices((sx, sy, sz), spec.edge_rounding_m).tolist()
        col = bc.createCollisionShape(bc.GEOM_MESH, vertices=verts)
    else:
        col = bc.createCollisionShape(bc.GEOM_BOX, halfExtents=half)
    return col, bc.createVisualShape(bc.GEOM_BOX, halfExtents=half, rgbaColor=rgba), sz / 2


def spawn_item(
    bc: BulletClient, spec: ItemSpec, xy_m: tuple[float, float], floor_z_m: float, yaw_rad: float
) -> int:
    """Place one item resting on a floor at height ``floor_z_m``; returns its body id."""
    col, vis, h = _collision_shape(bc, spec)
    q = Rotation.from_euler("z", yaw_rad).as_quat().tolist()
    body = bc.createMultiBody(
        spec.mass_kg, col, vis, basePosition=[xy_m[0], xy_m[1], floor_z_m + h + 1e-4], baseOrientation=q
    )
    bc.changeDynamics(
        body,
        -1,
        lateralFriction=spec.lateral_friction,
        rollingFriction=spec.rolling_friction,
        spinningFriction=spec.spinning_friction,
        restitution=spec.restitution,
        contactStiffness=spec.compliance.contact_stiffness_n_m,
        contactDamping=spec.compliance.contact_damping_n_s_m,
        linearDamping=0.04,
        angularDamping=0.04,
    )
    return body
