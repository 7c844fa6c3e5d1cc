"""What the camera saw, in the scoop-grasp planner: a bowl's hull is solid, its cavity is not.
A bowl standing against a wall is planned down the wall only when the planner knows where the
camera saw into it; down a wall the fingers and scoop must squeeze the object between them."""

from __future__ import annotations

import math

import numpy as np
import pybullet
import trimesh
from pybullet_utils import bullet_client

from scoopcell.app.config.objects import load_object_set
from scoopcell.planners.objects import GraspObject
from scoopcell.planners.scoop_grasp.plan import VARIABLES, BenchBounds, ScoopGraspModel, plan_scoop_grasp
from scoopcell.planners.scoop_grasp.poses import T_world_object, object_in_plane, sliding_frame
from scoopcell.vision.free_space import DepthView


def _camera(eye: np.ndarray, target: np.ndarray) -> np.ndarray:
    """T_world_camera with OpenCV axes (z forward, y down) looking from ``eye`` at ``target``."""
    z = (target - eye) / np.linalg.norm(target - eye)
    x = np.cross(z, [0.0, 0.0, 1.0])
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.stack([x, np.cross(z, x), z], 1)
    T[:3, 3] = eye
    return T


def _render(meshes: list[trimesh.Trimesh], T_wc: np.ndarray, w: int = 120, h: int = 90) -> DepthView:
    """A depth image of ``meshes`` (m along the optical axis, 0: no hit) by pybullet's ray test."""
    f = w / 2 / math.tan(0.5)  # 57° across
    K = np.array([[f, 0.0, w / 2], [0.0, f, h / 2], [0.0, 0.0, 1.0]])
    v, u = np.mgrid[0:h, 0:w]
    rays_c = np.stack([(u.ravel() - K[0, 2]) / f, (v.ravel() - K[1, 2]) / f, np.ones(u.size)], 1)
    ends = T_wc[:3, 3] + 3.0 * rays_c @ T_wc[:3, :3].T
    client = bullet_client.BulletClient(connection_mode=pybullet.DIRECT)
    try:
        for m in meshes:
            shape = client.createCollisionShape(
                pybullet.GEOM_MESH,
                vertices=m.vertices.tolist(),
                indices=m.faces.ravel().tolist(),
                flags=pybullet.GEOM_FORCE_CONCAVE_TRIMESH,
            )
            client.createMultiBody(0.0, shape)
        hits = []
        for k in range(0, len(ends), 4096):
            chunk = ends[k : k + 4096]
            hits += client.rayTestBatch([list(T_wc[:3, 3])] * len(chunk), chunk.tolist())
    finally:
        client.disconnect()
    depth = np.array(
        [(np.asarray(hit[3]) - T_wc[:3, 3]) @ T_wc[:3, 2] if hit[0] >= 0 else 0.0 for hit in hits]
    )
    return DepthView(depth.reshape(h, w), K, T_wc)


def test_clearance_is_how_far_in_front_of_the_seen_surface_a_point_lies() -> None:
    K = np.array([[100.0, 0.0, 40.0], [0.0, 100.0, 30.0], [0.0, 0.0, 1.0]])
    depth = np.full((60, 80), 1.0)
    depth[:, :20] = 0.0  # no return on the left quarter
    view = DepthView(depth, K, np.eye(4))
    pts = np.array([[0.0, 0.0, 0.4], [0.0, 0.0, 1.3], [-0.3, 0.0, 1.0], [5.0, 0.0, 1.0], [0.0, 0.0, -1.0]])
    c = view.clearance_m(pts)
    assert np.allclose(c[:2], [0.6, -0.3])  # in front (free), behind (hidden)
    assert np.isnan(c[2:]).all()  # no depth there, outside the image, behind the camera


def test_a_bowl_on_a_wall_is_planned_only_with_what_the_camera_saw_in_it() -> None:
    bowl = load_object_set()["metal_bowl"].mesh.copy()  # a cup: hollow, open at the top
    r = float(bowl.bounds[1][0])
    bowl.apply_translation([r, 0.0, 0.0])  # its rim touches the wall x = 0 (normal +x)
    wall = trimesh.creation.box([0.02, 1.0, 0.4], trimesh.transformations.translation_matrix([-0.01, 0, 0.2]))
    table = trimesh.creation.box(
        [1.0, 1.0, 0.02], trimesh.transformations.translation_matrix([0.5, 0, -0.01])
    )
    view = _render([bowl, wall, table], _camera(np.array([0.5, -0.3, 0.45]), bowl.centroid))
    hull = bowl.convex_hull
    T_wp = sliding_frame(np.array([1.0, 0.0, 0.0]), 0.0, hull, np.array([0.0, 0.0, -1.0]))
    obj: GraspObject = object_in_plane("bowl", hull, T_wp)
    T = T_world_object(hull, T_wp)
    assert np.allclose(trimesh.transform_points(obj.mesh.vertices, T), hull.vertices, atol=1e-9)

    def seen(pts_O: np.ndarray) -> np.ndarray:
        return view.clearance_m(pts_O @ T[:3, :3].T + T[:3, 3])

    bounds = BenchBounds().wall
    blind = plan_scoop_grasp(obj, plane="wall", seed=0, bounds=bounds)
    assert blind.fitness == 0.0  # its hull stands out beyond the straight fingers
    plans = [
        plan_scoop_grasp(obj, plane="wall", seed=s, bounds=bounds, seen_clearance=seen) for s in range(3)
    ]
    for plan in plans:
        assert plan.fitness > 0.0 and plan.gii > 0.0
        model = ScoopGraspModel(obj, carried_on_scoop=False, seen_clearance=seen)
        x = np.array([[plan.x[k] for k in VARIABLES]])
        straight_O = model.to_object(x, model.finger_points(x))[0, :, 0].reshape(-1, 3)
        # The straight fingers stand in the cavity, clear of the bowl's 2 mm wall (its outside
        # widens from 40 mm at the floor to 79.5 mm at the 53 mm rim), some below the rim.
        p = trimesh.transform_points(straight_O, T)
        rho, z = np.hypot(p[:, 0] - r, p[:, 1]), p[:, 2]
        outer = 0.040 + 0.0395 * np.clip(z, 0.0, 0.053) / 0.053
        assert np.all((z > 0.053 + 0.003) | ((rho < outer - 0.005) & (z > 0.005))), np.c_[rho, z]
        assert (z < 0.053).any()


def test_down_a_wall_fingers_that_push_the_object_off_the_scoop_are_no_grasp() -> None:
    """A pot standing against the wall (in the wall's frame, x down it, its hull reaching past
    the straight fingers): both fingers turned past 115° flex away from the scoop (more than
    friction takes up) and push the pot off it, which nothing opposes once the table is gone;
    turned less than 30° they press it on the scoop."""
    mesh = trimesh.creation.cylinder(radius=0.05, height=0.09, sections=32)
    mesh.apply_transform(trimesh.transformations.rotation_matrix(math.pi / 2, [0, 1, 0]))
    mesh.apply_translation([0.0, 0.0, 0.05])
    pot = GraspObject("pot_on_wall", 0.3, (100.0, 90.0), mesh)
    lo, hi = BenchBounds().wall.arrays()
    rng = np.random.default_rng(5)
    away, toward = rng.uniform(lo, hi, size=(2, 1000, 5))
    away[:, 0], away[:, 1] = rng.uniform(math.radians(115), math.radians(120), (2, 1000)) * [[1], [-1]]
    toward[:, :2] = rng.uniform(-math.radians(30), math.radians(30), (1000, 2))
    loose = ScoopGraspModel(pot, carried_on_scoop=False)
    strict = ScoopGraspModel(pot, carried_on_scoop=False, squeeze_balanced=True)
    for X in (away, toward):
        was, now = loose.evaluate(X)["gii"] > 0.0, strict.evaluate(X)["gii"] > 0.0
        assert was.sum() > 100 and not (now & ~was).any()
        if X is away:
            assert not now.any()
        else:  # pressing it on the scoop: kept
            assert now.sum() > 0.8 * was.sum()


def test_down_a_wall_the_scoop_touches_the_foot_of_what_it_grasps() -> None:
    """A bowl against the wall touches it with its rim only, at the top (its foot on the wall):
    a scoop that has slid on past the rim, or that stops above it, presses on nothing. No
    feasible pose leaves the foot off the scoop (the object frame: x down the wall)."""
    bowl = load_object_set()["metal_bowl"].mesh.copy()
    bowl.apply_translation([float(bowl.bounds[1][0]), 0.0, 0.0])  # rim on the wall x = 0
    hull = bowl.convex_hull
    T_wp = sliding_frame(np.array([1.0, 0.0, 0.0]), 0.0, hull, np.array([0.0, 0.0, -1.0]))
    obj = object_in_plane("bowl", hull, T_wp)
    model = ScoopGraspModel(obj, carried_on_scoop=False)  # the foot alone decides here
    lo, hi = BenchBounds().wall.arrays()
    X = np.random.default_rng(2).uniform(lo, hi, size=(6000, 5))
    feasible = model.evaluate(X)["feasible"]
    v = obj.mesh.vertices
    foot = v[v[:, 2] <= 0.008]  # what touches the wall, object frame
    c, s = np.cos(X[:, 3]), np.sin(X[:, 3])  # S: the object turned by γ, its centre d ahead
    x_S = c[:, None] * foot[:, 0] - s[:, None] * foot[:, 1] + X[:, 2:3]
    y_S = s[:, None] * foot[:, 0] + c[:, None] * foot[:, 1]
    g = model.geometry
    gap = np.hypot(
        np.maximum(np.abs(x_S) - g.scoop_length_m / 2, 0), np.maximum(np.abs(y_S) - g.scoop_width_m / 2, 0)
    ).min(-1)
    assert feasible.sum() > 100 and (gap > 0.01).sum() > 100  # many poses, many off the rim
    assert np.all(gap[feasible] <= 0.003)
