"""What the SoftHand's top grasp sees of its scene (thesis ch. 6.3.3): the object beside a wall
from one RGB-D frame — the cloud cropped to the bench, the table and the wall found by RANSAC
(``vision.scene_segmentation``), the object's hull completed on the planes it touches — in
the object frame O the planner works in: origin on the table under the hull's centroid, axes
the world's (z up), the wall's direction γc (from the object toward the wall) and its
distance from O's origin."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from scoopcell.devices.interfaces import RgbdFrame
from scoopcell.planners.objects import GraspObject
from scoopcell.vision.point_cloud import crop_box, depth_to_points
from scoopcell.vision.scene_segmentation import complete_on_planes, segment_scene


@dataclass(frozen=True)
class WallScene:
    """The object as the planner takes it: T_world_object (a translation: O's axes are the
    world's), its hull as a ``GraspObject`` in O, the wall's yaw γc in O (rad) and how far the
    wall's face is from O's origin along it (m)."""

    T_world_object: np.ndarray
    obj: GraspObject
    wall_yaw_rad: float
    wall_distance_m: float


def perceive_wall_scene(
    frame: RgbdFrame,
    workspace_lo_m: tuple[float, float, float],
    workspace_hi_m: tuple[float, float, float],
    seed: int = 0,
    min_object_points: int = 60,
) -> WallScene:
    """The scene of one frame (module doc). ValueError when there is no table, no wall beside
    the object, or too few object points."""
    pts = depth_to_points(frame.depth_m, frame.intrinsics.matrix(), frame.T_world_camera)
    pts = crop_box(pts, np.asarray(workspace_lo_m), np.asarray(workspace_hi_m))
    scene = segment_scene(pts, seed=seed, touch_m=0.012, min_plane_extent_m=0.2, support_gap_m=0.08)
    if len(scene.object_points) < min_object_points:
        raise ValueError(f"the object cluster has {len(scene.object_points)} points")
    tables = [p for p in scene.planes if p.kind == "table" and p.normal[2] > 0]
    walls = [scene.planes[i] for i in scene.touched if scene.planes[i].kind == "wall"]
    if not tables:
        raise ValueError("no table in view")
    if not walls:
        raise ValueError("the object touches no wall: a top grasp beside a wall needs one")
    table, wall = tables[0], walls[0]
    mesh = complete_on_planes(scene).object_mesh
    table_z = table.offset_m / float(table.normal[2])
    centre = np.asarray(mesh.centroid)
    origin = np.array([centre[0], centre[1], table_z])
    hull = mesh.copy()
    hull.apply_translation(-origin)
    u_c = -np.asarray(wall.normal[:2], dtype=float)  # the normal points out of the wall, into the room
    u_c /= np.linalg.norm(u_c)
    T = np.eye(4)
    T[:3, 3] = origin
    obj = GraspObject(name="seen", mass_kg=0.0, size_mm=(), mesh=hull)
    distance = float(np.dot(wall.normal, origin) - wall.offset_m)
    return WallScene(T, obj, math.atan2(float(u_c[1]), float(u_c[0])), distance)
