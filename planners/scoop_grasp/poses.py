"""Where the hand goes for a planned scoop grasp: the sliding plane's frame, the object in it
(what the GA plans on), and the approach, slide-start and slide-end poses of the TCP (the
hand frame H, see ``planners.scoop_grasp.bench_spec``) in the world.

Frames: ``P`` is the plane's frame — z along the plane's normal (out of the surface), origin
on the plane under the object's centroid, x the direction the scoop may slide along (on the
table: away from the arm's base; on a wall: down). The GA's scoop frame ``S`` sits in ``P``
as ``planners.scoop_grasp.plan`` defines it: the object's centre at S(d, 0), the object turned by
γ about z, so S's x axis points at −γ in P and S's origin is −d along it. The hand is S rolled
by α about its x axis (reached over the slide: ω = (v/ℓ)·α for a slide of length ℓ at speed v)
and pitched tip-down by the attack angle β, so the wedge tip leads.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

from scoopcell.planners.grippers.ssg import SoftScoopGripperGeometry
from scoopcell.planners.objects import GraspObject, floor_offset_m, rest_on_floor


def plane_frame(normal: np.ndarray, point_m: np.ndarray, slide_hint: np.ndarray) -> np.ndarray:
    """T_world_plane: z = ``normal``, x = ``slide_hint`` projected on the plane, origin the
    projection of ``point_m`` on the plane through... ``point_m`` itself (already on it)."""
    z = np.asarray(normal, dtype=float) / np.linalg.norm(normal)
    x = np.asarray(slide_hint, dtype=float) - (np.asarray(slide_hint) @ z) * z
    if np.linalg.norm(x) < 1e-6:
        raise ValueError("the slide direction is along the plane's normal")
    x /= np.linalg.norm(x)
    T = np.eye(4)
    T[:3, :3] = np.stack([x, np.cross(z, x), z], 1)
    T[:3, 3] = point_m
    return T


def sliding_frame(
    plane_normal: np.ndarray, plane_offset_m: float, hull: trimesh.Trimesh, slide_hint: np.ndarray
) -> np.ndarray:
    """The plane frame P for an object hull resting on the plane n·p = offset: origin under
    the hull's centroid."""
    n = np.asarray(plane_normal, dtype=float) / np.linalg.norm(plane_normal)
    c = np.asarray(hull.centroid)
    foot = c - (c @ n - plane_offset_m) * n
    return plane_frame(n, foot, slide_hint)


def T_world_object(hull_world: trimesh.Trimesh, T_world_plane: np.ndarray) -> np.ndarray:
    """The pose (4x4, world) of the GA's object frame: P moved to under the hull's bounding
    box's centre, its z = 0 at the hull's lowest point (``object_in_plane``'s frame)."""
    hull_P = hull_world.copy()
    hull_P.apply_transform(np.linalg.inv(T_world_plane))
    T_P_object = np.eye(4)
    T_P_object[:3, 3] = -floor_offset_m(hull_P)
    return np.asarray(T_world_plane @ T_P_object)


def object_in_plane(name: str, hull_world: trimesh.Trimesh, T_world_plane: np.ndarray) -> GraspObject:
    """The hull in P, resting on z = 0 and centred on P's z axis (the GA's object frame,
    ``T_world_object``; the mass is not used by the planner)."""
    mesh = hull_world.copy()
    mesh.apply_transform(np.linalg.inv(T_world_plane))
    mesh = rest_on_floor(mesh)  # = T_world_object's frame, to rounding
    return GraspObject(name=name, mass_kg=0.0, size_mm=tuple(float(v) * 1e3 for v in mesh.extents), mesh=mesh)


@dataclass(frozen=True)
class ScoopGraspPoses:
    """The TCP poses of one scoop grasp (world, 4x4) and the slide's length (m)."""

    T_approach: np.ndarray  # above the slide's start, clear of the plane
    T_slide_start: np.ndarray  # the scoop on the plane, its tip before the object
    T_slide_end: np.ndarray  # where the fingers flex
    slide_m: float
    normal_world: np.ndarray  # the plane's normal (out of the surface)


def grasp_poses(
    x: dict[str, float],
    obj: GraspObject,
    T_world_plane: np.ndarray,
    geometry: SoftScoopGripperGeometry,
    attack_rad: float,
    clearance_m: float,
    overtravel_m: float,
    approach_height_m: float,
    stop_planes: tuple[tuple[np.ndarray, float], ...] = (),
    tip_margin_m: float = 0.005,
) -> ScoopGraspPoses:
    """The poses for plan ``x`` (the GA's variables) of ``obj`` (in P) on the plane ``P``.
    The slide starts with the scoop's tip ``clearance_m`` before the object's nearest point
    and ends ``overtravel_m`` past the planned S (the object is pushed ahead as the wedge
    gets under it) — but short of every plane in ``stop_planes`` (world (n, offset), n out of
    the surface: a wall ahead of a table slide, the table below a wall slide) by
    ``tip_margin_m`` at the tip."""
    d, gamma, alpha = x["d_m"], x["gamma_rad"], x["alpha_rad"]
    u = np.array([np.cos(gamma), -np.sin(gamma), 0.0])  # S's x axis in P
    R_P_S = Rotation.from_euler("z", -gamma).as_matrix()
    verts = np.asarray(obj.mesh.convex_hull.vertices)
    near = float(
        np.min((verts - [0.0, 0.0, 0.0]) @ u)
    )  # the object's nearest point along u (P origin = centre)
    o_end = -d * u + overtravel_m * u  # S's origin at the slide's end
    R_wP = T_world_plane[:3, :3]
    tip_S = Rotation.from_euler("y", attack_rad).apply([geometry.scoop_length_m / 2, 0.0, 0.0])
    for n, offset in stop_planes:
        n = np.asarray(n, dtype=float)
        rate = float(n @ R_wP @ u)  # < 0: the slide runs toward the plane
        tip_w = T_world_plane[:3, 3] + R_wP @ (o_end + R_P_S @ tip_S)
        short = tip_margin_m - (float(n @ tip_w) - offset)
        if rate < -1e-6 and short > 0.0:
            o_end = o_end - (short / -rate) * u
    tip_end = float(o_end @ u) + geometry.scoop_length_m / 2
    start_back = max(tip_end - (near - clearance_m), 0.0)  # how far back the slide starts
    o_start = o_end - start_back * u

    def pose(origin_P: np.ndarray, roll: float, lift_m: float) -> np.ndarray:
        R = (
            R_P_S
            @ Rotation.from_euler("x", roll).as_matrix()
            @ Rotation.from_euler("y", attack_rad).as_matrix()
        )
        T_P = np.eye(4)
        T_P[:3, :3] = R
        T_P[:3, 3] = origin_P + np.array([0.0, 0.0, lift_m])
        return np.asarray(T_world_plane @ T_P)

    clearance_z = geometry.scoop_length_m / 2 * np.sin(attack_rad) + 0.002
    return ScoopGraspPoses(
        T_approach=pose(o_start, 0.0, approach_height_m),
        T_slide_start=pose(o_start, 0.0, clearance_z),
        T_slide_end=pose(o_end, alpha, clearance_z),
        slide_m=start_back,
        normal_world=T_world_plane[:3, 2].copy(),
    )
