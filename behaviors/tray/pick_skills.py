"""The four pick strategies of thesis ch. 8.2.3 (Fig. 8.4) as narrow skills over the Arm and
Gripper interfaces. Each takes the scan pose's sightings and ends with the scoops closed under
the item(s), still in the source container; ``lift`` raises them out.

- ``free``: top grasp centred on the item, the scoop tips running along the floor under it;
- ``wall``: the wall as the second finger — the gripper tilted toward the wall so its far scoop
  lies flat on the floor behind the item, slid toward the wall under force control (pressing
  the floor at a set force) until the item, wedged against the wall, stops it; then the
  wall-side scoop closes over it;
- ``target``: a narrow opening set by the target's own size, so the tips come down in the gaps;
  the closing direction and the grasp centre's shift along the scoops' width chosen to keep
  the neighbours out from under the closing plates (which would push them in or jam);
- ``multi``: a top grasp on the group's centre with an opening that spans the group (moved
  toward the container's centre near a wall rather than narrowed).

Frames: world (m, rad); the tool's x axis is the closing direction, z points down at a grasp.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Sequence
from dataclasses import dataclass, replace

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.behaviors.top_down import T_world_tcp_down, nearest_equivalent_yaw, tool_yaw
from scoopcell.behaviors.tray.scan import Sighting, SourceContainer
from scoopcell.behaviors.tray.strategy_choice import PickStrategy
from scoopcell.devices.errors import MotionRejected
from scoopcell.devices.interfaces import Arm, Gripper, MoveResult
from scoopcell.planners.grippers.dsg import (
    DoubleScoopGripperSpec,
    finger_half_width_m,
    finger_profile_m,
    finger_reach_m,
)


@dataclass(frozen=True)
class PickSettings:
    """Heights above the source floor (m), speeds (m/s), forces (N) and angles (rad) of the picks."""

    scan_height_m: float = 0.17
    approach_height_m: float = 0.06
    lift_height_m: float = 0.16
    floor_clearance_m: float = 0.0005
    descent_speed_m_s: float = 0.08
    contact_force_n: float = 8.0
    opening_margin_m: float = 0.0175
    target_margin_m: float = 0.015
    target_side_margin_m: float = 0.005
    close_effort: float = 0.4
    wall_force_n: float = 3.0
    wall_floor_stop_n: float = 4.0
    wall_slide_speed_m_s: float = 0.04
    wall_standoff_m: float = 0.015
    # Under a shelf board (``reach_in``): the tool's tilt in from the open side, and the scan
    # pose's height above the floor and distance in from the open side's wall.
    reach_in_tilt_rad: float = math.radians(60.0)
    reach_in_scan_tilt_rad: float = math.radians(35.0)  # less: the camera then sees the near floor
    reach_in_scan_height_m: float = 0.15
    reach_in_scan_inset_m: float = 0.03
    reach_in_staging_m: float = 0.10
    reach_in_lift_m: float = 0.05  # drawn back along the pipe after the grasp, before weighing
    reach_in_approach_m: float = 0.03  # above the floor contact, under the board
    reach_in_wrist_room_m: float = 0.04  # the wrist's reach beyond the flange, kept off the board


def gentle_pick_settings(
    settings: PickSettings,
    damage_force_n: float,
    gripper: DoubleScoopGripperSpec,
    side_contact_height_m: float = 0.0,
    margin: float = 0.7,
    min_slide_stop_n: float = 2.5,
) -> PickSettings:
    """``settings`` for food that is damaged by ``damage_force_n`` (N): the scoops close with
    at most ``margin`` of that squeeze — on the lever a pinch at ``side_contact_height_m``
    (m above the floor: how high the open scoops can touch the item's side) gives, when it is
    shorter than a resting load's —, and a wall slide stops when the push into the wall
    reaches half of it, but not below ``min_slide_stop_n`` (N), where the floor's friction on
    the sliding scoop would stop it. Never firmer than ``settings`` themselves."""
    close = min(
        settings.close_effort,
        gripper.close_effort_for_squeeze(margin * damage_force_n, side_contact_height_m),
    )
    stop = min(settings.wall_floor_stop_n, max(0.5 * damage_force_n, min_slide_stop_n))
    return replace(settings, close_effort=close, wall_floor_stop_n=stop)


@dataclass(frozen=True)
class GraspPlan:
    """Where and how to grasp: the grasp centre on the floor (world, m), the tool yaw (rad), the
    tip opening (m), the strategy, and for a wall grasp the wall's inward normal (world)."""

    strategy: PickStrategy
    centre_xy_m: tuple[float, float]
    yaw_rad: float
    opening_m: float
    wall_normal_in: tuple[float, float, float] | None = None
    tilt_rad: float = 0.0  # rotation about tool y; positive raises the tool's +x side
    item_half_across_m: float = 0.0
    reach_in: bool = False  # reached in from a roofed container's open side (``reach_in``)
    reach_in_depth_m: float = 0.0  # how far in the TCP may go then (from the floor's centre)


def _yaw_for(s: Sighting, reference_yaw_rad: float) -> float:
    """Tool yaw for one item: an elongated item's long axis along tool y (the scoops' width)."""
    if s.long_axis_yaw_rad is None:
        return reference_yaw_rad
    return nearest_equivalent_yaw(s.long_axis_yaw_rad + math.pi / 2, reference_yaw_rad)


def flat_opening_m(gripper: DoubleScoopGripperSpec) -> float:
    """The widest tip opening from which the tips still run along the floor when closing."""
    return 2.0 * gripper.tip_half_opening_m(gripper.flat_sweep_rad)


def widest_opening_m(gripper: DoubleScoopGripperSpec) -> float:
    """The tip opening with the fingers fully open (m)."""
    return 2.0 * gripper.tip_half_opening_m(gripper.max_open_rad)


def opening_for_m(extent_m: float, margin_m: float, gripper: DoubleScoopGripperSpec) -> float:
    """The tip opening for an item ``extent_m`` long along the closing direction: the extent
    and a margin each side within the tips' flat sweep (the margin shrunk to fit it); an item
    too long for that sweep with 5 mm each side gets the margin beyond it, up to the widest
    opening — the tips then start a little above the floor and meet it before they reach the
    item's ends (m)."""
    cap = flat_opening_m(gripper) if extent_m + 0.01 <= flat_opening_m(gripper) else widest_opening_m(gripper)
    return min(extent_m + 2 * margin_m, cap)


def plan_free(
    s: Sighting, reference_yaw_rad: float, gripper: DoubleScoopGripperSpec, settings: PickSettings
) -> GraspPlan:
    """Top grasp centred on a single free item."""
    yaw = _yaw_for(s, reference_yaw_rad)
    opening = opening_for_m(_across_toward(s, yaw), settings.opening_margin_m, gripper)
    return GraspPlan("free", (float(s.centre_m[0]), float(s.centre_m[1])), yaw, opening)


def plan_multi(
    group: list[Sighting],
    reference_yaw_rad: float,
    gripper: DoubleScoopGripperSpec,
    settings: PickSettings,
    source: SourceContainer,
    item_long_m: float = 0.0,
) -> GraspPlan:
    """One top grasp under a group of items ``item_long_m`` long (m): centred on the group's
    extent, opened to span it, closing across its narrower side (elongated items: their long
    axes along the scoops' width, as one's would lie) — or, where the group sticks out of one
    grasp that way (``_overhang_m``) or the open fingers would not fit the container, along
    the other heading or the container's sides."""
    pts = np.array([g.centre_m[:2] for g in group])
    elongated = [g for g in group if g.long_axis_yaw_rad is not None]
    if elongated:
        # Lying side by side: keep their long axes along the scoops' width.
        preferred = _yaw_for(elongated[0], reference_yaw_rad)
    elif len(group) >= 2:
        _, vecs = np.linalg.eigh(np.cov((pts - pts.mean(axis=0)).T))
        minor = vecs[:, 0]
        preferred = nearest_equivalent_yaw(math.atan2(minor[1], minor[0]), reference_yaw_rad)
    else:
        preferred = reference_yaw_rad
    yaws = (preferred, reference_yaw_rad, reference_yaw_rad + math.pi / 2, preferred + math.pi / 2)
    plans = [_multi_at(group, pts, yaw, gripper, settings) for yaw in yaws]

    # First the headings that keep the whole group within one grasp (between the scoops' side
    # walls, within the widest opening): a row of touching items seen as one outline has the
    # row's long axis, not an item's, and across it the walls come down on the outer items.
    # Each at its full opening, moved in from a wall, or narrowed to 5 mm beyond the group.
    def overhang_m(plan: GraspPlan) -> float:
        return _overhang_m(group, pts, plan.yaw_rad, gripper, settings, item_long_m)

    for plan in plans:
        span_x, _ = _group_span_m(group, pts, plan.yaw_rad)
        if overhang_m(plan) == 0.0:
            placed = _placed_in(plan, pts, gripper, settings, source, span_x + 0.01)
            if placed is not None:
                return placed
    plans.sort(key=overhang_m)
    for plan in plans:
        if _fits(
            np.asarray(plan.centre_xy_m), plan.yaw_rad, _envelope(gripper, plan.opening_m, source), source
        ):
            return plan
    for plan in plans:
        placed = _placed_in(plan, pts, gripper, settings, source, plan.opening_m)
        if placed is not None:
            return placed
    # Nowhere fits the full opening: the widest opening that fits, in any of the directions
    # (a narrower grasp that takes most of the group beats a refused one).
    best = plans[0]
    for plan in plans:
        w = plan.opening_m
        while w > flat_opening_m(gripper) / 2:
            w -= 0.005
            if _fits(np.asarray(plan.centre_xy_m), plan.yaw_rad, _envelope(gripper, w, source), source):
                if w > best.opening_m or best is plans[0]:
                    best = replace(plan, opening_m=w)
                break
    return best


def _placed_in(
    plan: GraspPlan,
    pts: np.ndarray,
    gripper: DoubleScoopGripperSpec,
    settings: PickSettings,
    source: SourceContainer,
    min_opening_m: float,
) -> GraspPlan | None:
    """``plan`` where its open fingers fit the container: as it is; near a wall, moved toward
    the container's centre along the closing direction by up to the opening's margin (the tips
    still land beyond the group); or narrowed in 5 mm steps down to ``min_opening_m``. None
    when none of these fits."""
    centre = np.asarray(plan.centre_xy_m)
    if _fits(centre, plan.yaw_rad, _envelope(gripper, plan.opening_m, source), source):
        return plan
    inward = np.asarray(source.centre_xy_m) - pts.mean(axis=0)
    x_axis = np.array([math.cos(plan.yaw_rad), math.sin(plan.yaw_rad)])
    toward = math.copysign(1.0, float(inward @ x_axis))
    envelope = _envelope(gripper, plan.opening_m, source)
    for step in np.arange(0.0025, settings.opening_margin_m + 1e-9, 0.0025):
        moved = centre + x_axis * toward * step
        if _fits(moved, plan.yaw_rad, envelope, source):
            return replace(plan, centre_xy_m=(float(moved[0]), float(moved[1])))
    w = plan.opening_m - 0.005
    while w >= min_opening_m:
        if _fits(centre, plan.yaw_rad, _envelope(gripper, w, source), source):
            return replace(plan, opening_m=w)
        w -= 0.005
    return None


def _envelope(
    gripper: DoubleScoopGripperSpec, opening_m: float, source: SourceContainer
) -> tuple[float, float]:
    """Half extents (m, tool x and y) of what the open fingers, tips on the source floor, need
    clear of the walls: their outward reach up to the wall's height (higher parts pass over
    it), and the scoops' width."""
    reach = finger_reach_m(gripper, gripper.open_angle_for_width(opening_m), source.wall_height_m + 0.005)
    return reach, finger_half_width_m(gripper)


def _multi_at(
    group: list[Sighting],
    pts: np.ndarray,
    yaw: float,
    gripper: DoubleScoopGripperSpec,
    settings: PickSettings,
) -> GraspPlan:
    x_axis = np.array([math.cos(yaw), math.sin(yaw)])
    y_axis = np.array([-x_axis[1], x_axis[0]])
    lo_x, hi_x, lo_y, hi_y = _group_bounds_m(group, pts, yaw)
    centre = x_axis * (lo_x + hi_x) / 2 + y_axis * (lo_y + hi_y) / 2
    # A group wider than the tips' flat sweep gets a wider opening: the tips start a little
    # above the floor and meet it as they close, pushing the outer items in.
    opening = min(hi_x - lo_x + 2 * settings.opening_margin_m, widest_opening_m(gripper))
    return GraspPlan("multi", (float(centre[0]), float(centre[1])), yaw, opening)


def _group_bounds_m(group: list[Sighting], pts: np.ndarray, yaw: float) -> tuple[float, float, float, float]:
    """The group's extent (m) at heading ``yaw``: lowest and highest along the closing
    direction (tool x), then across it (tool y), in world-xy coordinates along those axes."""
    x_axis = np.array([math.cos(yaw), math.sin(yaw)])
    y_axis = np.array([-x_axis[1], x_axis[0]])
    half_x = np.array([_across_toward(g, yaw) / 2 for g in group])
    half_y = np.array([_across_toward(g, yaw + math.pi / 2) / 2 for g in group])
    ax, ay = pts @ x_axis, pts @ y_axis
    return (
        float(np.min(ax - half_x)),
        float(np.max(ax + half_x)),
        float(np.min(ay - half_y)),
        float(np.max(ay + half_y)),
    )


def _group_span_m(group: list[Sighting], pts: np.ndarray, yaw: float) -> tuple[float, float]:
    """The group's extent (m) along the closing direction at heading ``yaw`` and across it."""
    lo_x, hi_x, lo_y, hi_y = _group_bounds_m(group, pts, yaw)
    return hi_x - lo_x, hi_y - lo_y


def _item_length_seen_m(s: Sighting, item_long_m: float) -> float:
    """One item's length as the outline ``s`` shows it (m): the outline's length, or its width
    where that is nearer the item's length ``item_long_m`` (a row of items lying side by side
    across their long axes: the row is long, each item as long as the row is wide)."""
    if item_long_m > 0.0 and abs(s.width_m - item_long_m) < abs(s.length_m - item_long_m):
        return s.width_m
    return s.length_m


def _overhang_m(
    group: list[Sighting],
    pts: np.ndarray,
    yaw: float,
    gripper: DoubleScoopGripperSpec,
    settings: PickSettings,
    item_long_m: float = 0.0,
) -> float:
    """How far (m) the group at heading ``yaw`` sticks out of what one grasp covers: across the
    closing direction, beyond the room between the scoops' side walls — or, for an item
    (``item_long_m`` long) that is longer than that room, beyond 5 mm more than the item as it
    is seen (its ends then press on the walls, as they do when it is taken alone: 100 mm celery
    sticks between walls 96 mm apart are held, scooped end-on they are pushed off); along it,
    beyond the widest opening less its margins. 0 when the group lies within both."""
    span_x, span_y = _group_span_m(group, pts, yaw)
    longest_item_m = max(_item_length_seen_m(g, item_long_m) for g in group)
    room_m = max(gripper.scoop_inner_width_m, longest_item_m + 0.005)
    max_open = widest_opening_m(gripper) - 2 * settings.opening_margin_m
    return max(span_y - room_m, 0.0) + max(span_x - max_open, 0.0)


def _fits(
    centre: np.ndarray,
    yaw: float,
    half: tuple[float, float],
    source: SourceContainer,
    margin_m: float = 0.008,
) -> bool:
    """Whether a tool-aligned box of half extents ``half`` centred at ``centre`` (world xy)
    with heading ``yaw`` lies inside the source's inner floor."""
    c, s_ = math.cos(yaw), math.sin(yaw)
    cy, sy = math.cos(source.long_axis_yaw_rad), math.sin(source.long_axis_yaw_rad)
    hx, hy = source.half_size_m
    for ex in (-half[0], half[0]):
        for ey in (-half[1], half[1]):
            p = centre + np.array([c * ex - s_ * ey, s_ * ex + c * ey]) - np.asarray(source.centre_xy_m)
            lx, ly = cy * p[0] + sy * p[1], -sy * p[0] + cy * p[1]
            if abs(lx) > hx - margin_m or abs(ly) > hy - margin_m:
                return False
    return True


def plate_sweep_half_m(gripper: DoubleScoopGripperSpec, open_rad: float) -> float:
    """How far from the tool axis (m, along the closing direction) the scoop plates' outer
    bottom edges reach with the fingers opened by ``open_rad``: closing, the plates come down
    over everything out to there, and food lying there is pushed in or jams them."""
    return float(finger_profile_m(gripper, open_rad)[2, 0])


def plan_target(
    target: Sighting,
    others: list[Sighting],
    reference_yaw_rad: float,
    gripper: DoubleScoopGripperSpec,
    settings: PickSettings,
    source: SourceContainer,
) -> tuple[GraspPlan, float]:
    """A narrow grasp of one item among others, and its cost (lower is better). The opening is
    the item's size plus a small margin, so the tips come down in the gaps between the items;
    the closing direction and the grasp centre's shift along the scoops' width (the item may
    lie anywhere across the plate) are chosen, among those whose open fingers fit in the
    container, to keep the neighbours out of the region the closing plates sweep (out to
    their outer edges along the closing direction, the scoops' width across it): a neighbour
    there is pushed in with the target or jams the scoops half closed. Cost: the neighbours'
    overlap with that region (m, summed), ten times what the item itself sticks out of the
    open tips or the room between the scoops' side walls, plus 100 when no direction fits the
    container."""
    c = np.asarray(target.centre_m[:2], dtype=float)
    half_w = gripper.scoop_width_m / 2
    yaws = [reference_yaw_rad + k * math.pi / 24 for k in range(24)]
    if target.long_axis_yaw_rad is not None:
        # First across the item (its long axis along the scoops' width), or along it: the thin
        # wedge tips slide under its ends, and its neighbours, lying beside it, stay off the
        # plates; other headings only where they keep the neighbours clearer.
        across = _yaw_for(target, reference_yaw_rad)
        yaws = [across, across + math.pi / 2, *yaws]
    best: tuple[float, float, np.ndarray, float] | None = None
    for yaw in yaws:
        size = _across_toward(target, yaw)
        half_y = _across_toward(target, yaw + math.pi / 2) / 2
        opening = opening_for_m(size, settings.target_margin_m, gripper)
        open_rad = gripper.open_angle_for_width(opening)
        envelope = _envelope(gripper, opening, source)
        sweep = plate_sweep_half_m(gripper, open_rad)
        x_axis = np.array([math.cos(yaw), math.sin(yaw)])
        y_axis = np.array([-x_axis[1], x_axis[0]])
        max_shift = max(half_w - half_y - settings.target_side_margin_m, 0.0)
        # Longer than the open tips leave room for, the tips come down on its ends; wider than
        # the scoops, their borders on its sides: either squeezes it instead of scooping it.
        misfit = 10.0 * (
            max(size + 2 * settings.target_side_margin_m - opening, 0.0)
            + max(2 * half_y - gripper.scoop_inner_width_m, 0.0)
        )
        for shift in np.linspace(-max_shift, max_shift, 2 * int(max_shift / 0.005) + 1):
            centre = c + y_axis * shift
            cost = misfit + (0.0 if _fits(centre, yaw, envelope, source) else 100.0)
            for o in others:
                d = np.asarray(o.centre_m[:2]) - centre
                pen_x = sweep + _across_toward(o, yaw) / 2 - abs(float(d @ x_axis))
                pen_y = (
                    half_w
                    + settings.target_side_margin_m
                    + _across_toward(o, yaw + math.pi / 2) / 2
                    - abs(float(d @ y_axis))
                )
                cost += max(min(pen_x, pen_y), 0.0)
            cost += 0.01 * abs(shift) + 1e-4 * abs(yaw - reference_yaw_rad)
            if best is None or cost < best[0]:
                best = (cost, yaw, centre, opening)
    assert best is not None
    cost, yaw, centre, opening = best
    plan = GraspPlan(
        "target",
        (float(centre[0]), float(centre[1])),
        nearest_equivalent_yaw(yaw, reference_yaw_rad),
        opening,
    )
    return plan, cost


def best_target_plan(
    sightings: list[Sighting],
    reference_yaw_rad: float,
    gripper: DoubleScoopGripperSpec,
    settings: PickSettings,
    source: SourceContainer,
    tried_xy_m: Sequence[np.ndarray] = (),
    tried_radius_m: float = 0.025,
) -> tuple[GraspPlan, Sighting]:
    """Of every item seen, the one whose target grasp costs least (see ``plan_target``); items
    within ``tried_radius_m`` of a failed attempt's item (``tried_xy_m``, world xy) are passed
    over while others remain — the same grasp on the same item fails the same way."""
    fresh = [
        t
        for t in sightings
        if all(np.hypot(*(np.asarray(t.centre_m[:2]) - xy)) > tried_radius_m for xy in tried_xy_m)
    ]
    scored = []
    for t in fresh or sightings:
        plan, cost = plan_target(
            t, [o for o in sightings if o is not t], reference_yaw_rad, gripper, settings, source
        )
        scored.append((cost, plan, t))
    cost, plan, t = min(scored, key=lambda x: x[0])
    return plan, t


def plan_wall(
    s: Sighting,
    reference_yaw_rad: float,
    gripper: DoubleScoopGripperSpec,
    settings: PickSettings,
    source: SourceContainer,
) -> GraspPlan:
    """A wall grasp: the tool's +x (the wall-side scoop) points into the nearest wall. Near a
    corner the slide runs beside the item, away from the side wall, so that the scoops' width
    clears it (while the item stays within that width): a scoop landing on the side wall's rim
    would slide over the item."""
    n_in = np.asarray(s.wall_normal_in, dtype=float)
    into_wall = math.atan2(-n_in[1], -n_in[0])
    centre = np.asarray(s.centre_m[:2], dtype=float) + _corner_offset_m(s, n_in, gripper, source)
    # The DSG is symmetric: keep the yaw nearest the present one (no wrist flip) and tilt the
    # other way when the tool's +x then points away from the wall.
    yaw = nearest_equivalent_yaw(into_wall, reference_yaw_rad)
    sign = 1.0 if math.cos(yaw - into_wall) > 0 else -1.0
    return GraspPlan(
        "wall",
        (float(centre[0]), float(centre[1])),
        yaw,
        flat_opening_m(gripper),
        wall_normal_in=(float(n_in[0]), float(n_in[1]), 0.0),
        tilt_rad=sign * gripper.flat_sweep_rad,
        item_half_across_m=_across_toward(s, yaw) / 2,
    )


def _corner_offset_m(
    s: Sighting,
    n_in: np.ndarray,
    gripper: DoubleScoopGripperSpec,
    source: SourceContainer,
    margin_m: float = 0.006,
) -> np.ndarray:
    """The world-xy shift along the wall that keeps the fingers' width ``margin_m`` clear of
    the side walls, no more than keeps the item inside the scoops' width (zero mid-wall)."""
    along = np.array([-n_in[1], n_in[0]])
    long_dir = source.to_world_dir(np.array([1.0, 0.0]))[:2]
    half_room = source.half_size_m[0] if abs(float(along @ long_dir)) > 0.5 else source.half_size_m[1]
    u = float((np.asarray(s.centre_m[:2]) - np.asarray(source.centre_xy_m)) @ along)
    need = finger_half_width_m(gripper) + margin_m
    item_half = _across_toward(s, math.atan2(along[1], along[0])) / 2
    most = max(gripper.scoop_width_m / 2 - 0.5 * item_half, 0.0)  # at least ¾ of it on the scoop
    shift = 0.0
    if half_room - u < need:  # the side wall at +along is too close
        shift = -(need - (half_room - u))
    elif half_room + u < need:
        shift = need - (half_room + u)
    return along * float(np.clip(shift, -most, most))


def _across_toward(s: Sighting, yaw_rad: float) -> float:
    """The item's extent along the direction ``yaw_rad``."""
    if s.long_axis_yaw_rad is None:
        return s.length_m
    a = s.long_axis_yaw_rad - yaw_rad
    return abs(math.cos(a)) * s.length_m + abs(math.sin(a)) * s.width_m


def _tilted(T: np.ndarray, tilt_rad: float) -> np.ndarray:
    """``T`` rotated about its own y axis so that its +x side points down by ``tilt_rad`` (the
    tool's bottom swings toward +x)."""
    out = T.copy()
    out[:3, :3] = T[:3, :3] @ Rotation.from_rotvec([0.0, tilt_rad, 0.0]).as_matrix()
    return out


def grasp(
    arm: Arm,
    gripper: Gripper,
    plan: GraspPlan,
    source: SourceContainer,
    settings: PickSettings,
) -> MoveResult:
    """Execute ``plan`` from above the source: approach, reach the floor, close the scoops."""
    s = settings
    z0 = source.floor_z_m
    cx, cy = plan.centre_xy_m
    if plan.strategy == "wall":
        return _wall_grasp(arm, gripper, plan, source, s)
    # Narrow the scoops to the plan's opening high above, turn, then go down to the item.
    gripper.open(plan.opening_m)
    plan = turn_in_place(arm, plan)
    arm.move_linear(T_world_tcp_down((cx, cy, z0 + s.approach_height_m), plan.yaw_rad))
    r = arm.guarded_move_linear(
        T_world_tcp_down((cx, cy, z0 + s.floor_clearance_m), plan.yaw_rad),
        s.contact_force_n,
        s.descent_speed_m_s,
    )
    gripper.close(s.close_effort)
    return r


def _wall_grasp(
    arm: Arm, gripper: Gripper, plan: GraspPlan, source: SourceContainer, s: PickSettings
) -> MoveResult:
    """The wall as the second finger: tilt the tool so the scoop away from the wall lies flat on
    the floor behind the item, slide it along the floor toward the wall under force control
    (pressing the floor at a set force, so the wedge stays under the item whatever the floor's
    height) until the item, wedged against the wall, stops it; then close the wall-side scoop
    over the item and turn back to level while lifting."""
    assert plan.wall_normal_in is not None
    n_in = np.asarray(plan.wall_normal_in)
    to_wall = -n_in
    z0 = source.floor_z_m
    c = np.array([*plan.centre_xy_m, z0])
    g_open = plan.opening_m
    phi = abs(plan.tilt_rad)
    # The far tip, behind the item by the standoff; the TCP is half an opening toward the wall.
    far_tip = c - to_wall * (plan.item_half_across_m + s.wall_standoff_m)
    tcp_xy = far_tip + to_wall * (g_open / 2) * math.cos(phi)
    tcp_z = z0 + (g_open / 2) * math.sin(phi)
    gripper.open(g_open)
    # Turn in place high above, then straight lines down to the start and into the tilt: the
    # arm stays on its IK branch and the open fingers never sweep over the walls.
    plan = turn_in_place(arm, plan)
    level = T_world_tcp_down(
        (tcp_xy[0], tcp_xy[1], z0 + source.wall_height_m + s.approach_height_m), plan.yaw_rad
    )
    reach(arm, level)
    above = _tilted(level, plan.tilt_rad)
    reach(arm, above)
    return slide_on_floor(
        arm, gripper, above, tcp_z, to_wall, plan.item_half_across_m * 2 + s.wall_standoff_m + 0.03, s
    )


def slide_on_floor(
    arm: Arm,
    gripper: Gripper,
    above: np.ndarray,
    tcp_z_m: float,
    direction: np.ndarray,
    distance_m: float,
    s: PickSettings,
) -> MoveResult:
    """From ``above`` (the tool tilted so one scoop lies flat): set the flat scoop on the floor,
    the TCP then at ``tcp_z_m`` (world), slide it ``distance_m`` along ``direction`` (world,
    unit) pressing the floor, until what it pushes stops it, and close. The floor is reached
    as a contact move (the envelope check would refuse a wall's nearness): the sensor is
    zeroed in free air first, in this orientation, and every force below (and the weighing of
    what the scoops carry, before the tool is levelled) is against that tare."""
    arm.guarded_move_linear(above, s.contact_force_n, s.descent_speed_m_s)
    touch = above.copy()
    touch[2, 3] = tcp_z_m - 0.01
    down = np.array([0.0, 0.0, -1.0])
    arm.force_move_linear(touch, down, 1.0, s.wall_slide_speed_m_s, stop_force_n=s.wall_floor_stop_n)
    slide = arm.tcp_pose()
    slide[:3, 3] += np.asarray(direction, dtype=float) * max(distance_m, 0.0)
    r = arm.force_move_linear(
        slide, down, s.wall_force_n, s.wall_slide_speed_m_s, stop_force_n=s.wall_floor_stop_n
    )
    gripper.close(s.close_effort)
    return r


def reach(arm: Arm, T_world_tcp: np.ndarray) -> MoveResult:
    """A straight line to ``T_world_tcp`` where one exists (it keeps the arm on its IK branch),
    else a checked joint move (a line may cross a wrist singularity or a joint limit)."""
    try:
        return arm.move_linear(T_world_tcp)
    except MotionRejected:
        return arm.move_to_pose(T_world_tcp)


def turn_in_place(arm: Arm, plan: GraspPlan) -> GraspPlan:
    """Turn the tool to the plan's yaw where it is; if the wrist cannot get there within its
    limits, turn to the symmetric yaw (+π, the tilt mirrored) instead. Returns the plan used."""
    here = arm.tcp_pose()[:3, 3]
    try:
        arm.move_linear(T_world_tcp_down(here, plan.yaw_rad))
        return plan
    except MotionRejected:
        flipped = replace(
            plan, yaw_rad=plan.yaw_rad + (math.pi if plan.yaw_rad < 0 else -math.pi), tilt_rad=-plan.tilt_rad
        )
        arm.move_linear(T_world_tcp_down(here, flipped.yaw_rad))
        return flipped


def lift(arm: Arm, source: SourceContainer, settings: PickSettings) -> MoveResult:
    """Raise the closed scoops straight up to the lift height above the source floor, keeping
    the grasp's orientation (the wrist sensor's tare is the one taken in that orientation just
    before the grasp, so what it reads now is what the scoops carry). Under a shelf that the
    tilted hand of a wall grasp would hit, as high as it goes clear of it, but at least 3 cm
    above the container's walls."""
    here = arm.tcp_pose()
    top = source.floor_z_m + settings.lift_height_m
    lowest = min(source.floor_z_m + source.wall_height_m + 0.03, top)
    heights = np.arange(top, lowest - 1e-9, -0.02)
    for z in heights[:-1]:
        up = here.copy()
        up[2, 3] = z
        with contextlib.suppress(MotionRejected):
            return reach(arm, up)
    up = here.copy()
    up[2, 3] = heights[-1]
    return reach(arm, up)  # the last height tried: refused, it says why


def level_tool(arm: Arm) -> MoveResult | None:
    """Turn the tool level about its present heading, where it is (a tilted wall grasp is
    levelled clear of the walls); nothing to do when it is level."""
    here = arm.tcp_pose()
    level = T_world_tcp_down(here[:3, 3], tool_yaw(here))
    if np.allclose(level[:3, :3], here[:3, :3], atol=1e-3):
        return None
    return reach(arm, level)
