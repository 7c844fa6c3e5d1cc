"""The SSG's model-based choices inside a learned grasp (thesis ch. 5.2.2), all read from the
heightmap: where the scoop's tip goes down (on free table just past the edge of the object at
the grasp point, so that the learned pixel says which object and the rule says where its side
is), the scoop's inclination α from the object's height and what lies behind the tip (nearly
flat under a low object, tilted under a taller one, when that scoop comes down clear of what
lies behind), each finger's dovetail (turned inward on an object narrower than the fingers'
span, and away from clutter by a 2D mask of the extended fingertips); and the hand's pose.

The thesis descends at the chosen pixel itself; putting the tip at the object's edge instead is
this model's choice, so that one pixel on an object serves whatever the object's size.

Frame H of the SSG: origin at the scoop's centre, x from the palm to the tip, z up from the
plate (``planners.grippers.ssg``). A grasp at tip point q with yaw β and inclination α has
``R_world_H = Rz(β) · Ry(α)``: the tip points along β and down by α; α near 90° holds the plate
nearly orthogonal to the table, the fingers then facing along β."""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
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
    # a low object (its top on the heightmap at most ``low_object_m``) is taken with the scoop
    # nearly flat: its side is too low to ride up a 45° wedge, which pushes it along instead
    shallow_rad: float = math.radians(15.0)
    low_object_m: float = 0.045
    # "orthogonal": as steep as the iiwa reaches with the SSG's 45° mount over the whole
    # workspace (89 % of the positions × 16 headings at 70°, 66 % at 90°)
    orthogonal_rad: float = math.radians(70.0)
    clutter_height_m: float = 0.015
    palm_depth_m: float = 0.03  # the palm's footprint behind the plate's upper end
    clearance_tolerance_m: float = 0.005  # how far the heightmap may rise into the scoop's path
    dovetail_step_rad: float = math.radians(15.0)
    max_dovetail_rad: float = math.radians(60.0)
    tip_radius_m: float = 0.01
    tilted_tip_behind_m: float = 0.03  # a tilted scoop's tip this far behind the grasp point
    # where the heightmap shows the object's edge: the tip lands on the free table this far
    # beyond it, found within ``max_tip_search_m`` of the grasp point along −β
    tip_margin_m: float = 0.01
    tip_band_m: float = 0.015
    tip_side_margin_m: float = 0.01  # the band reaches this far past each side of the scoop
    max_tip_search_m: float = 0.15
    slide_end_behind_m: float = 0.01  # a tilted slide ends with the tip this far behind the point
    # a shallow slide goes on under the low object until its tip is this far short of the
    # object's far side (the heightmap's), however near its edge the point was
    shallow_far_margin_m: float = 0.015
    # a height step this large between neighbouring pixels separates two objects
    object_edge_step_m: float = 0.02


def grasp_frame(
    tip_m: np.ndarray, yaw_rad: float, alpha_rad: float, spec: SoftScoopGripperSpec
) -> np.ndarray:
    """T_world_H with the scoop's tip at ``tip_m`` (world), heading ``yaw_rad``, pitched down by ``alpha_rad``."""
    R = Rotation.from_euler("z", yaw_rad).as_matrix() @ Rotation.from_euler("y", alpha_rad).as_matrix()
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = np.asarray(tip_m, dtype=float) - R[:, 0] * spec.scoop_length_m / 2
    return T


def _rect_coords(
    hm: Heightmap, centre_xy: np.ndarray, along: np.ndarray, half_len: float, half_wid: float
) -> tuple[np.ndarray, np.ndarray]:
    """The pixels whose centres lie in a rectangle of the table (world, m) centred at
    ``centre_xy`` with its length along ``along``: a bool H×W mask, and each such pixel's
    coordinate along ``along`` from the centre (m)."""
    ws = hm.workspace
    n = ws.pixels
    rows, cols = np.indices((n, n))
    x0, y0 = ws.origin_xy_m
    px = x0 + (cols + 0.5) * ws.resolution_m - centre_xy[0]
    py = y0 + (rows + 0.5) * ws.resolution_m - centre_xy[1]
    a = px * along[0] + py * along[1]
    b = -px * along[1] + py * along[0]
    inside = (np.abs(a) <= half_len) & (np.abs(b) <= half_wid)
    return inside, a[inside]


def _pixels_in_rect(
    hm: Heightmap, centre_xy: np.ndarray, along: np.ndarray, half_len: float, half_wid: float
) -> np.ndarray:
    """Heights of the pixels whose centres lie in a rectangle (world, m) of the table."""
    inside, _ = _rect_coords(hm, centre_xy, along, half_len, half_wid)
    return np.asarray(hm.height_m[inside])


def tip_behind_m(alpha_rad: float, spec: SoftScoopGripperSpec, rules: SsgGraspRules) -> float:
    """How far behind the grasp point (along −β) the scoop's tip goes down when the heightmap
    shows no free table within reach behind it: a tilted scoop slides its tip under the object
    from ``tilted_tip_behind_m`` behind; a steep one stands behind the object with the fingers as
    far ahead, the point midway between plate and fingers."""
    if alpha_rad <= rules.tilted_rad + 1e-9:
        return rules.tilted_tip_behind_m
    return spec.palm_height_m / 2 * math.sin(alpha_rad)


def free_table_behind_m(
    hm: Heightmap, point_m: np.ndarray, yaw_rad: float, spec: SoftScoopGripperSpec, rules: SsgGraspRules
) -> float | None:
    """How far behind ``point_m`` (along −β, m) the heightmap first shows free table under the
    scoop's tip: a band as wide as the scoop (and ``tip_side_margin_m`` on each side) and
    ``tip_band_m`` deep, its centre inside the
    workspace, with no pixel above the clutter height. Beyond the workspace the camera's map
    shows nothing, which is not free table (objects lie across its edge). 0 when the point
    itself is on free table; None when no such band lies within ``max_tip_search_m``."""
    d = heading(yaw_rad)
    step = hm.workspace.resolution_m
    half_band = rules.tip_band_m / 2
    for k in range(int(rules.max_tip_search_m / step) + 1):
        s = k * step
        centre = np.asarray(point_m[:2], dtype=float) - d * (s + half_band)
        try:
            hm.workspace.world_to_pixel(centre)
        except ValueError:
            return None
        h = _pixels_in_rect(hm, centre, d, half_band, spec.scoop_width_m / 2 + rules.tip_side_margin_m)
        if float(h.max()) <= rules.clutter_height_m:
            return s
    return None


def grasp_tip(
    hm: Heightmap, point_m: np.ndarray, yaw_rad: float, spec: SoftScoopGripperSpec, rules: SsgGraspRules
) -> tuple[np.ndarray, float]:
    """The scoop's tip on the table (world, m) and the inclination α for a grasp of the object
    at ``point_m`` with heading β. The tip goes down on the free table ``tip_margin_m`` beyond the
    object's edge behind the point, as the heightmap shows it (so the scoop meets the object's
    side, not its top, whatever its size); tilted when the square behind that tip is free, else
    steep. With no free table in reach, the fixed offsets of ``tip_behind_m``."""
    d = np.array([math.cos(yaw_rad), math.sin(yaw_rad), 0.0])
    base = np.array([point_m[0], point_m[1], 0.0])
    low = object_top_m(hm, point_m, rules) <= rules.low_object_m
    free = free_table_behind_m(hm, point_m, yaw_rad, spec, rules)
    if free is not None:
        tip = base - d * (free + rules.tip_margin_m)
        return tip, scoop_inclination(hm, tip, yaw_rad, spec, rules, low)
    tilted_tip = base - d * tip_behind_m(rules.tilted_rad, spec, rules)
    alpha = scoop_inclination(hm, tilted_tip, yaw_rad, spec, rules, low)
    return base - d * tip_behind_m(alpha, spec, rules), alpha


def object_top_m(hm: Heightmap, point_m: np.ndarray, rules: SsgGraspRules) -> float:
    """The top (m above the table) of the object at ``point_m`` on the heightmap (``object_at``);
    the height at the point where it lies on free table."""
    region = object_at(hm, point_m, rules)
    if region.any():
        return float(hm.height_m[region].max())
    return float(point_m[2])


def tilted_slide_m(
    tip_m: np.ndarray, point_m: np.ndarray, yaw_rad: float, min_slide_m: float, rules: SsgGraspRules
) -> float:
    """How far a tilted scoop slides its tip along β on the table (m): from where it went down
    to ``slide_end_behind_m`` behind the grasp point, at least ``min_slide_m``."""
    behind = float(np.dot(np.asarray(point_m[:2]) - np.asarray(tip_m[:2]), heading(yaw_rad)))
    return max(min_slide_m, behind - rules.slide_end_behind_m)


def extent_ahead_m(hm: Heightmap, region: np.ndarray, point_m: np.ndarray, yaw_rad: float) -> float:
    """How far the heightmap region reaches past ``point_m`` along heading β (m; NaN when empty)."""
    if not region.any():
        return float("nan")
    rows, cols = np.nonzero(region)
    res, (x0, y0) = hm.workspace.resolution_m, hm.workspace.origin_xy_m
    xy = np.column_stack([x0 + (cols + 0.5) * res, y0 + (rows + 0.5) * res])
    return float(np.max((xy - np.asarray(point_m[:2])) @ heading(yaw_rad)))


def shallow_slide_m(
    tip_m: np.ndarray,
    point_m: np.ndarray,
    yaw_rad: float,
    ahead_m: float,
    min_slide_m: float,
    spec: SoftScoopGripperSpec,
    rules: SsgGraspRules,
) -> float:
    """How far a shallow scoop slides its tip along β on the table (m): under the low object
    to ``shallow_far_margin_m`` short of its far side (``ahead_m`` past the point; at most a
    scoop's length past it), and at least as far as ``tilted_slide_m``."""
    tilted = tilted_slide_m(tip_m, point_m, yaw_rad, min_slide_m, rules)
    if not math.isfinite(ahead_m):
        return tilted
    behind = float(np.dot(np.asarray(point_m[:2]) - np.asarray(tip_m[:2]), heading(yaw_rad)))
    under = min(ahead_m - rules.shallow_far_margin_m, spec.scoop_length_m)
    return max(tilted, behind + under)


def scoop_clears(
    hm: Heightmap,
    tip_xy_m: np.ndarray,
    yaw_rad: float,
    alpha_rad: float,
    spec: SoftScoopGripperSpec,
    rules: SsgGraspRules,
) -> bool:
    """Whether the scoop, inclined by α with its tip down at ``tip_xy_m``, comes down without
    meeting what the heightmap shows behind the tip: every pixel under the plate is lower than
    the plate's underside there (s·tan α at distance s behind the tip), and under the palm
    (``palm_depth_m`` past the plate's end) lower than the plate's top end, within
    ``clearance_tolerance_m``. Outside the workspace counts as free."""
    d = heading(yaw_rad)
    plate_m = spec.scoop_length_m * math.cos(alpha_rad)
    depth = plate_m + rules.palm_depth_m
    centre = np.asarray(tip_xy_m[:2], dtype=float) - d * depth / 2
    inside, a = _rect_coords(hm, centre, d, depth / 2, spec.scoop_width_m / 2)
    behind = depth / 2 - a  # distance behind the tip (m)
    underside = np.minimum(behind, plate_m) * math.tan(alpha_rad)
    return bool(np.all(hm.height_m[inside] <= underside + rules.clearance_tolerance_m))


def scoop_inclination(
    hm: Heightmap,
    tip_xy_m: np.ndarray,
    yaw_rad: float,
    spec: SoftScoopGripperSpec,
    rules: SsgGraspRules,
    low_object: bool = False,
) -> float:
    """α: the first of shallow (for a ``low_object`` only) and tilted at which the scoop comes
    down at ``tip_xy_m`` clear of what lies behind it (``scoop_clears``), else orthogonal (the
    thesis's "obstacle-free or cluttered"; the shallow choice is this model's, see
    ``SsgGraspRules``)."""
    for alpha, allowed in ((rules.shallow_rad, low_object), (rules.tilted_rad, True)):
        if allowed and scoop_clears(hm, tip_xy_m, yaw_rad, alpha, spec, rules):
            return alpha
    return rules.orthogonal_rad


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


def object_at(hm: Heightmap, point_m: np.ndarray, rules: SsgGraspRules) -> np.ndarray:
    """The pixels of the object at ``point_m`` (bool H×W): the heightmap's connected region above
    the clutter height that holds the point, split from its neighbours where the height steps by
    more than ``object_edge_step_m`` between adjacent pixels, and grown over its own rim; at a
    point on a rim that is all steps (a cup's side seen from above), the occupied region there.
    Empty when the point is on free table."""
    h = hm.height_m.astype(np.float32)
    occupied = h > rules.clutter_height_m
    kernel = np.ones((3, 3), np.uint8)
    step = cv2.dilate(h, kernel) - cv2.erode(h, kernel)
    smooth = (occupied & (step <= rules.object_edge_step_m)).astype(np.uint8)
    _, labels = cv2.connectedComponents(smooth, connectivity=4)
    try:
        r, c = hm.workspace.world_to_pixel(np.asarray(point_m[:2]))
    except ValueError:
        return np.zeros_like(occupied)
    r0, r1, c0, c1 = max(r - 2, 0), r + 3, max(c - 2, 0), c + 3
    near = labels[r0:r1, c0:c1]
    if not near.any():
        # on a steep rim (every pixel near it a step): the object is the occupied region there
        if not occupied[r0:r1, c0:c1].any():
            return np.zeros_like(occupied)
        _, labels = cv2.connectedComponents(occupied.astype(np.uint8), connectivity=8)
        near = labels[r0:r1, c0:c1]
    ids, counts = np.unique(near[near > 0], return_counts=True)
    region = (labels == ids[np.argmax(counts)]).astype(np.uint8)
    return (cv2.dilate(region, kernel, iterations=2) > 0) & occupied


def width_across_m(hm: Heightmap, region: np.ndarray, yaw_rad: float) -> float:
    """The extent (m) of a heightmap region across heading β (along the scoop's width)."""
    rows, cols = np.nonzero(region)
    if rows.size == 0:
        return 0.0
    ws = hm.workspace
    x0, y0 = ws.origin_xy_m
    x = x0 + (cols + 0.5) * ws.resolution_m
    y = y0 + (rows + 0.5) * ws.resolution_m
    lateral = -x * math.sin(yaw_rad) + y * math.cos(yaw_rad)
    return float(lateral.max() - lateral.min()) + ws.resolution_m


def converging_dovetail_rad(width_m: float, spec: SoftScoopGripperSpec) -> float:
    """How far each finger turns inward (rad, ≥ 0) so that its curling tip comes down on an
    object ``width_m`` across instead of past its side: its tip aimed at a quarter of the
    object's width from the middle when the object is narrower than the fingers' span, else 0."""
    if width_m <= 0.0 or width_m >= 2 * spec.finger_offset_m:
        return 0.0
    return math.atan2(spec.finger_offset_m - width_m / 4, spec.finger_axis_height_m)


def finger_dovetails(
    hm: Heightmap,
    T_world_H: np.ndarray,
    spec: SoftScoopGripperSpec,
    rules: SsgGraspRules,
    target: np.ndarray | None = None,
    yaw_rad: float = 0.0,
) -> tuple[float, float]:
    """(θR, θL): each finger turned outward (θR > 0, θL < 0) in steps until its extended tip,
    where the descent brings it, misses the clutter on the heightmap; at most ``max_dovetail_rad``.
    The extended tip lies on the dovetail's axis, so a finger whose tip would land on clutter
    turns all the way out.
    ``target`` (bool H×W, ``object_at``): the object to grasp at heading ``yaw_rad``. It does not
    count as clutter (the fingers close over it), and when it is narrower than the fingers' span
    they start turned inward (``converging_dovetail_rad``) so that they close on it."""
    start = 0.0
    if target is not None and target.any():
        hm = Heightmap(hm.color, np.where(target, 0.0, hm.height_m).astype(np.float32), hm.workspace)
        start = -converging_dovetail_rad(width_across_m(hm, target, yaw_rad), spec)
    out = []
    for side, sign in (("r", 1.0), ("l", -1.0)):
        theta = start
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


def grasp_pose(
    hm: Heightmap,
    point_m: np.ndarray,
    yaw_rad: float,
    spec: SoftScoopGripperSpec,
    rules: SsgGraspRules,
    clearance_m: float,
) -> tuple[np.ndarray, np.ndarray, float]:
    """Where a grasp's checked descent ends: T_world_H with the scoop at ``grasp_tip``'s tip
    and inclination, raised so that the hand's lowest point is ``clearance_m`` above the table;
    with that tip (world, m) and α (rad)."""
    tip, alpha = grasp_tip(hm, point_m, yaw_rad, spec, rules)
    T = grasp_frame(tip, yaw_rad, alpha, spec)
    T[2, 3] += lowest_point_lift_m(T, spec, clearance_m)
    return T, tip, alpha


def push_frame(point_m: np.ndarray, yaw_rad: float, spec: SoftScoopGripperSpec) -> np.ndarray:
    """T_world_H of a push's start: the scoop flat on the table at ``point_m`` (x, y), its y
    axis along the push's direction ``yaw_rad`` (H's x at β − 90°)."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("z", yaw_rad - math.pi / 2).as_matrix()
    T[:3, 3] = [point_m[0], point_m[1], spec.scoop_thickness_m]
    return T
