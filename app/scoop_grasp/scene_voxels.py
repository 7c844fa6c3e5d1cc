"""The object and the wall it stands against, as the scoop-selection CNN sees them (thesis
ch. 6.2.5, Fig. 6.7): one depth frame of the cell's camera, cropped to the workspace, the scene
segmented within the workspace (planes by RANSAC, the object's cluster), and every point
within 0.15 m of the object's centre — the object, the table, the wall — voxelised in a 32³ grid of 0.3 m centred on the object, x along the wall's
normal (so the pair, not where it stands, is what the grid shows)."""

from __future__ import annotations

import numpy as np

from scoopcell.behaviors.scoop_grasp.executor import ScoopGraspSettings
from scoopcell.devices.interfaces import DepthCamera
from scoopcell.vision.point_cloud import crop_box, depth_to_points
from scoopcell.vision.scene_segmentation import segment_scene
from scoopcell.vision.voxels import voxelise, wall_frame

GRID_EDGE_M = 0.3
GRID_N = 32


def scene_voxels(camera: DepthCamera, settings: ScoopGraspSettings) -> np.ndarray:
    """(32, 32, 32) occupancy of the object and its surroundings (ValueError when the scene
    has no object cluster)."""
    frame = camera.read_rgbd()
    everything = depth_to_points(frame.depth_m, frame.intrinsics.matrix(), frame.T_world_camera)
    pts = crop_box(everything, np.asarray(settings.workspace_lo_m), np.asarray(settings.workspace_hi_m))
    scene = segment_scene(
        pts,
        seed=settings.seed,
        min_plane_extent_m=settings.min_plane_extent_m,
        support_gap_m=settings.support_gap_m,
    )
    centre = scene.object_points.mean(0)
    walls = [p for p in scene.planes if p.kind == "wall"]
    if walls:
        wall = min(walls, key=lambda p: abs(float(p.distance_m(centre[None])[0])))
        normal = wall.normal if float(wall.distance_m(centre[None])[0]) > 0 else -wall.normal
    else:
        normal = np.array([1.0, 0.0, 0.0])
    # the grid bounds what it shows: the wall beyond the workspace's crop is in it
    return voxelise(everything, centre, wall_frame(normal), GRID_EDGE_M, GRID_N)
