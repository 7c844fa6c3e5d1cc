"""Random objects of the four shapes of thesis ch. 4 (sphere, cylinder, hollow, cuboid) seen by
the cell's depth camera on the table, as the primitives grasp perceives them: rendered by
PyBullet (visual shapes only: a camera needs no collisions) and segmented by the executor's
``perceive_object``."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import trimesh

from scoopcell.behaviors.primitives.executor import PrimitiveGraspSettings, perceive_object
from scoopcell.planners.objects import CupObject, OpenBoxObject, build_object, rest_on_floor
from scoopcell.planners.specs import DepthCameraSpec, SimSpec
from scoopcell.sim_cell.depth_camera import SimDepthCamera
from scoopcell.sim_cell.furniture import add_table
from scoopcell.sim_cell.physics_world import PhysicsWorld

CAMERA = DepthCameraSpec(
    eye_m=(0.45, -0.50, 0.70), target_m=(0.60, 0.0, 0.0), width_px=320, height_px=240, hfov_rad=1.2, far_m=2.0
)


def random_mesh(shape: str, rng: np.random.Generator) -> trimesh.Trimesh:
    """A mesh of ``shape`` with sizes drawn from the ranges of the thesis's objects."""
    if shape == "sphere":
        r = rng.uniform(0.018, 0.06)
        m = trimesh.creation.icosphere(subdivisions=3, radius=1.0).apply_scale(r * rng.uniform(0.85, 1.15, 3))
    elif shape == "cylinder":
        m = trimesh.creation.cylinder(
            radius=rng.uniform(0.015, 0.05), height=rng.uniform(0.08, 0.25), sections=32
        )
        if rng.random() < 0.5:  # lying
            m.apply_transform(trimesh.transformations.rotation_matrix(math.pi / 2, [0, 1, 0]))
    elif shape == "hollow":
        if rng.random() < 0.6:
            rb = rng.uniform(0.03, 0.07)
            e = CupObject(
                name="cup",
                shape="cup",
                mass_kg=0.1,
                bottom_radius_m=rb,
                top_radius_m=rb * rng.uniform(1.0, 1.6),
                height_m=rng.uniform(0.04, 0.12),
                wall_m=0.004,
                floor=bool(rng.random() < 0.8),
            )
        else:
            e = OpenBoxObject(
                name="box",
                shape="open_box",
                mass_kg=0.1,
                size_m=tuple(rng.uniform([0.07, 0.07, 0.05], [0.16, 0.16, 0.12])),
                wall_m=0.004,
            )
        m = build_object(e, Path(".")).mesh
    else:
        m = trimesh.creation.box(rng.uniform([0.025, 0.03, 0.025], [0.12, 0.2, 0.16]))
    return rest_on_floor(m)


def clouds(shape: str, n: int, seed: int, tmp: Path) -> list[np.ndarray]:
    """``n`` clouds (world, m) of random ``shape`` objects, each turned and placed at random."""
    rng = np.random.default_rng(seed)
    world = PhysicsWorld(SimSpec(), seed=seed)
    try:
        add_table(world.bc)
        camera = SimDepthCamera(world, CAMERA, seed=seed)
        settings = PrimitiveGraspSettings()
        out = []
        for i in range(n):
            mesh = random_mesh(shape, rng)
            path = tmp / f"{shape}_{seed}_{i}.obj"
            mesh.export(path)
            vis = world.bc.createVisualShape(
                world.bc.GEOM_MESH, fileName=str(path), rgbaColor=[0.8, 0.3, 0.3, 1]
            )
            yaw = rng.uniform(-math.pi, math.pi)
            q = world.bc.getQuaternionFromEuler([0.0, 0.0, yaw])
            xy = np.array([0.55, 0.0]) + rng.uniform(-0.03, 0.03, 2)
            body = world.bc.createMultiBody(0.0, -1, vis, [xy[0], xy[1], 0.0], q)
            try:
                out.append(perceive_object(camera.read_rgbd(), settings))
            finally:
                world.bc.removeBody(body)
        return out
    finally:
        world.close()
