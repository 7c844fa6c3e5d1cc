"""The SSG's model-based choices inside a learned grasp (thesis ch. 5.2.2): the scoop's
inclination α from the clutter behind the scoop, and each finger's dovetail turned away
from clutter by a 2D mask of the hand on the heightmap; and the hand's pose for a grasp.

Frame H of the SSG: origin at the scoop's centre, x from the palm to the tip, z up from the
plate (``planners.grippers.ssg``). A grasp at tip point q with yaw β and inclination α has
``R_world_H = Rz(β) · Ry(α)``: the tip points along β and down by α; α near 90° holds the plate
nearly orthogonal to the table, the fingers then facing along β."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.planners.declutter.actions import heading
from scoopcell.planners.declutter.heightmap import Heightmap
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec


@dataclass(frozen=True)
class SsgGraspRules:
    """The rules' parameters (m, rad): α when the square behind the scoop is free, the
    height above the table that counts as clutter, how much of the square may be cluttered,
    the dovetail step and limit of the finger mask, the fingertip's radius on the mask."""

    tilted_rad: float = math.radians(45.0)
    # "orthogonal": as steep as the iiwa reaches with the SSG's 45° mount over the whole
    # workspace (89 % of the positions × 16 headings at 70°, 66 % at 90°)
    orthogonal_rad: float = math.radians(70.0)
    clutter_height_m: float = 0.015
    max_cluttered_fraction: float = 0.5
    dovetail_step_rad: float = math.radians(15.0)
    max_dovetail_rad: float = math.radians(60.0)
    tip_radius_m: float = 0.01
    tilted_tip_behind_m: float = 0.03  # a tilted scoop's tip this far behind the grasp point


def grasp_frame(
    tip_m: np.ndarray, yaw_rad: float, alpha_rad: float, spec: SoftScoopGripperSpec
) -> np.ndarray:
    """T_world_H with the scoop's tip at ``tip_m`` (world), heading ``yaw_rad``, pitched down by ``alpha_rad``."""
    R = Rotation.from_euler("z", yaw_rad).as_matrix() @ Rotation.from_euler("y", alpha_rad).as_matrix()
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = np.asarray(tip_m, dtype=float) - R[:, 0] * spec.scoop_length_m / 2
    return T


def _pixels_in_rect(
    hm: Heightmap, centre_xy: np.ndarray, along: np.ndarray, half_len: float, half_wid: float
) -> np.ndarray:
    """Heights of the pixels whose centres lie in a rectangle (world, m) of the table."""
    ws = hm.workspace
    n = ws.pixels
    rows, cols = np.indices((n, n))
    x0, y0 = ws.origin_xy_m
    px = x0 + (cols + 0.5) * ws.resolution_m - centre_xy[0]
    py = y0 + (rows + 0.5) * ws.resolution_m - centre_xy[1]
    a = px * along[0] + py * along[1]
    b = -px * along[1] + py * along[0]
    inside = (np.abs(a) <= half_len) & (np.abs(b) <= half_wid)
    return np.asarray(hm.height_m[inside])


def tip_behind_m(alpha_rad: float, spec: SoftScoopGripperSpec, rules: SsgGraspRules) -> float:
    """How far behind the grasp point (along −β) the scoop's tip goes down: a tilted scoop
    slides its tip under the object from ``tilted_tip_behind_m`` behind; a steep one stands
    behind the object with the fingers as far ahead, the point midway between plate and fingers."""
    if alpha_rad <= rules.tilted_rad + 1e-9:
        return rules.tilted_tip_behind_m
    return spec.palm_height_m / 2 * math.sin(alpha_rad)


def grasp_tip(
    hm: Heightmap, point_m: np.ndarray, yaw_rad: float, spec: SoftScoopGripperSpec, rules: SsgGraspRules
) -> tuple[np.ndarray, float]:
    """The scoop's tip on the table (world, m) and the inclination α for a grasp of the object
    at ``point_m`` with heading β: tilted when the square behind the tilted tip is free."""
    d = np.array([math.cos(yaw_rad), math.sin(yaw_rad), 0.0])
    base = np.array([point_m[0], point_m[1], 0.0])
    tilted_tip = base - d * tip_behind_m(rules.tilted_rad, spec, rules)
    alpha = scoop_inclination(hm, tilted_tip, yaw_rad, spec, rules)
    return base - d * tip_behind_m(alpha, spec, rules), alpha


def scoop_inclination(
    hm: Heightmap, tip_xy_m: np.ndarray, yaw_rad: float, spec: SoftScoopGripperSpec, rules: SsgGraspRules
) -> float:
    """α: tilted when the square the tilted scoop and palm cover behind the tip is free of
    clutter (outside the workspace counts as free), else orthogonal."""
    d = heading(yaw_rad)
    depth = spec.scoop_length_m * math.cos(rules.tilted_rad) + 0.03  # the plate's and palm's footprint
    centre = np.asarray(tip_xy_m[:2]) - d * depth / 2
    h = _pixels_in_rect(hm, centre, d, depth / 2, spec.scoop_width_m / 2)
    if h.size == 0:
        return rules.tilted_rad
    cluttered = float(np.mean(h > rules.clutter_height_m))
    return rules.tilted_rad if cluttered <= rules.max_cluttered_fraction else rules.orthogonal_rad


def fingertip_points_H(
    spec: SoftScoopGripperSpec, side: str, dovetail_rad: float, flex_rad: tuple[float, ...] = (0.0,)
) -> np.ndarray:
    """A finger's tip in H (m) at each of ``flex_rad``, its dovetail at ``dovetail_rad``:
    the chain lies along x and curls toward the dovetail-turned −z (``sim_cell.grippers.ssg_model``)."""
    y0 = spec.finger_offset_m if side == "r" else -spec.finger_offset_m
    down = np.array([0.0, math.sin(dovetail_rad), -math.cos(dovetail_rad)])
    pts = []
    for f in flex_rad:
        a = b = 0.0
        for k, length in enumerate(spec.phalanx_lengths_m, start=1):
            a += length * math.cos(k * f / len(spec.phalanx_lengths_m))
            b += length * math.sin(k * f / len(spec.phalanx_lengths_m))
        base = np.array([-spec.scoop_length_m / 2, y0, spec.finger_axis_height_m])
        pts.append(base + np.array([a, 0.0, 0.0]) + b * down)
    return np.asarray(pts)


def _tip_hits(hm: Heightmap, T_world_H: np.ndarray, pts_H: np.ndarray, radius_m: float) -> bool:
    """Whether any fingertip point lands in or on the clutter: a heightmap pixel within
    ``radius_m`` of its table projection is higher than the point."""
    pts = pts_H @ T_world_H[:3, :3].T + T_world_H[:3, 3]
    for p in pts:
        h = _pixels_in_rect(hm, p[:2], np.array([1.0, 0.0]), radius_m, radius_m)
        if h.size and float(h.max()) > p[2]:
            return True
    return False


def finger_dovetails(
    hm: Heightmap, T_world_H: np.ndarray, spec: SoftScoopGripperSpec, rules: SsgGraspRules
) -> tuple[float, float]:
    """(θR, θL): each finger turned outward (θR > 0, θL < 0) in steps until its extended tip,
    where the descent brings it, misses the clutter on the heightmap; at most ``max_dovetail_rad``."""
    out = []
    for side, sign in (("r", 1.0), ("l", -1.0)):
        theta = 0.0
        while theta < rules.max_dovetail_rad - 1e-9 and _tip_hits(
            hm, T_world_H, fingertip_points_H(spec, side, sign * theta), rules.tip_radius_m
        ):
            theta += rules.dovetail_step_rad
        out.append(sign * theta)
    return out[0], out[1]


def lowest_point_lift_m(T_world_H: np.ndarray, spec: SoftScoopGripperSpec, clearance_m: float) -> float:
    """How far to raise a grasp pose so that the hand's lowest point (the scoop's tip or an
    extended fingertip) is ``clearance_m`` above the table (m; negative lowers it)."""
    tip_H = np.array([spec.scoop_length_m / 2, 0.0, 0.0])
    pts_H = np.vstack([tip_H, fingertip_points_H(spec, "r", 0.0)[:1], fingertip_points_H(spec, "l", 0.0)[:1]])
    z = pts_H @ T_world_H[2, :3] + T_world_H[2, 3]
    return clearance_m - float(z.min())
