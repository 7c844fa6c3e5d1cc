"""The ways an object can be set down on a table: its stable resting poses (trimesh's
quasi-static analysis), one of each shape, and the object turned into one of them.

Frames: a rotation R (3x3) turns the object frame of ``GraspObject`` (resting on z = 0,
centred on the z axis) into the frame of the new pose before it is put back on z = 0.
"""

from __future__ import annotations

import dataclasses

import numpy as np
import trimesh
from scipy.spatial import ConvexHull

from scoopcell.planners.objects import GraspObject, rest_on_floor


def turned_object(obj: GraspObject, R: np.ndarray) -> GraspObject:
    """``obj`` turned by ``R`` (3x3, object frame) and set back on the floor z = 0, centred."""
    mesh = obj.mesh.copy()
    T = np.eye(4)
    T[:3, :3] = R
    mesh.apply_transform(T)
    return dataclasses.replace(obj, mesh=rest_on_floor(mesh))


def _shape_key(obj: GraspObject, R: np.ndarray) -> np.ndarray:
    """(height, the footprint's two sides sorted, the square root of its area; m) of ``obj``
    turned by ``R``: two poses with the same key stand alike (a box on one face or on the
    opposite one), a cylinder as tall as it is wide does not standing and lying."""
    v = np.asarray(obj.mesh.convex_hull.vertices) @ R.T
    ext = v.max(axis=0) - v.min(axis=0)
    area_m2 = float(ConvexHull(v[:, :2]).volume)  # a 2D hull's volume is its area
    return np.array([ext[2], *sorted(ext[:2]), np.sqrt(area_m2)])


def resting_poses(
    obj: GraspObject, min_probability: float = 0.03, same_within_m: float = 0.005
) -> tuple[np.ndarray, ...]:
    """The distinct resting poses of ``obj`` as rotations (3x3) from its own: first its own
    (identity), then each other stable pose (``trimesh.poses.compute_stable_poses`` about its
    centre of mass) that a drop lands in with probability ≥ ``min_probability``, summed over
    the poses that stand alike (height and footprint sides within ``same_within_m``: a
    faceted cylinder lying on any of its facets is one pose). An object that keeps upright
    (``GraspObject.keep_upright``) has its own pose only."""
    own = np.eye(3)
    if obj.keep_upright:
        return (own,)
    transforms, probs = trimesh.poses.compute_stable_poses(obj.mesh, center_mass=obj.com_m, n_samples=1)
    groups: list[tuple[np.ndarray, np.ndarray, float]] = [(_shape_key(obj, own), own, np.inf)]
    for T, p in zip(transforms, probs, strict=True):
        R = np.asarray(T)[:3, :3]
        key = _shape_key(obj, R)
        for k, (other, R0, p0) in enumerate(groups):
            if np.all(np.abs(key - other) <= same_within_m):
                groups[k] = (other, R0, p0 + float(p))
                break
        else:
            groups.append((key, R, float(p)))
    return tuple(R for _, R, p in groups if p >= min_probability)
