"""The pick plans' geometry: where a target grasp puts its scoops among neighbours, and how
far the open fingers reach at a container wall's height, and how high a lift goes under a shelf."""

from __future__ import annotations

import math

import numpy as np
import pytest

from scoopcell.behaviors.tray.pick_skills import (
    PickSettings,
    best_target_plan,
    gentle_pick_settings,
    lift,
    plan_multi,
    plan_target,
    plan_wall,
    plate_sweep_half_m,
)
from scoopcell.behaviors.tray.scan import Sighting, SourceContainer, free_drop_xy_m, split_pile
from scoopcell.devices.errors import MotionRejected
from scoopcell.planners.grippers.dsg import finger_half_width_m, finger_profile_m, finger_reach_m
from scoopcell.planners.tray.cell_spec import CellSpec
from scoopcell.vision.food_detection import FoodDetection

BIN = SourceContainer("bin", (0.0, 0.0), 0.0, (0.15, 0.12), 0.0, (0.9, 0.9, 0.9), 0.05)


def _round(x: float, y: float, d: float = 0.03) -> Sighting:
    det = FoodDetection((0.0, 0.0), (x, y), d, d, 0.0, 0.05, d * d)
    return Sighting(np.array([x, y, 0.015]), None, d, d, 0.05, np.array([1.0, 0.0, 0.0]), det)


def _overlap_m(plan, other: Sighting, cell: CellSpec) -> float:
    """How deep ``other`` lies in the region the closing plates of ``plan`` come down on (m)."""
    g = cell.gripper
    sweep = plate_sweep_half_m(g, g.open_angle_for_width(plan.opening_m))
    d = other.centre_m[:2] - np.asarray(plan.centre_xy_m)
    x = np.array([math.cos(plan.yaw_rad), math.sin(plan.yaw_rad)])
    y = np.array([-x[1], x[0]])
    r = other.length_m / 2
    side = g.scoop_width_m / 2 + PickSettings().target_side_margin_m + r
    return max(min(sweep + r - abs(d @ x), side - abs(d @ y)), 0.0)


def _holds_target(plan, target: Sighting, cell: CellSpec) -> bool:
    """The target between the open tips along the closing direction, on the plate across it."""
    d = target.centre_m[:2] - np.asarray(plan.centre_xy_m)
    x = np.array([math.cos(plan.yaw_rad), math.sin(plan.yaw_rad)])
    r = target.length_m / 2
    return (
        abs(d @ x) + r < plan.opening_m / 2
        and abs(d @ np.array([-x[1], x[0]])) + r <= cell.gripper.scoop_width_m / 2
    )


def test_a_target_grasp_keeps_its_neighbours_out_of_the_closing_scoops(cell: CellSpec) -> None:
    """Meatballs around a target, 120-150 degrees apart as the trials lay them out: the grasp
    turns and shifts along the scoops' width (the target may lie anywhere across the plate)
    so that the neighbours are clear of the closing plates, or as little under them as the
    layout allows — less than any grasp centred on the target."""
    g, s = cell.gripper, PickSettings()
    target = _round(0.0, 0.0)
    roomy = [_round(0.075, 0.0), _round(0.075 * math.cos(2.6), 0.075 * math.sin(2.6))]
    plan, _ = plan_target(target, roomy, 0.0, g, s, BIN)
    assert _holds_target(plan, target, cell)
    assert [_overlap_m(plan, o, cell) for o in roomy] == [0.0, 0.0]
    tight = [_round(0.065, 0.0), _round(0.065 * math.cos(2.1), 0.065 * math.sin(2.1))]
    plan, _ = plan_target(target, tight, 0.0, g, s, BIN)
    assert _holds_target(plan, target, cell)
    ours = sum(_overlap_m(plan, o, cell) for o in tight)
    for k in range(24):
        centred = type(plan)("target", (0.0, 0.0), k * math.pi / 24, plan.opening_m)
        assert ours < sum(_overlap_m(centred, o, cell) for o in tight)
    # Of the three items, the one whose grasp leaves the others clearest is taken.
    chosen, seen = best_target_plan([target, *roomy], 0.0, g, s, BIN)
    assert sum(_overlap_m(chosen, o, cell) for o in [target, *roomy] if o is not seen) == 0.0


def test_the_open_fingers_pass_over_a_wall_lower_than_their_raised_plates(cell: CellSpec) -> None:
    g = cell.gripper
    closed = finger_profile_m(g, 0.0)
    assert closed[1].tolist() == pytest.approx([0.001, 0.0])  # the tip, on the TCP
    assert closed[2].tolist() == pytest.approx([g.scoop_depth_m + 0.001, 0.0])  # the plate's outer edge
    wide = math.radians(60)
    # Near the floor the fingers reach no farther than the tips; at a tall wall's height, the
    # plates' raised outer edges.
    assert finger_reach_m(g, wide, 0.001) == pytest.approx(g.tip_half_opening_m(wide), abs=2e-3)
    low, tall = finger_reach_m(g, wide, 0.02), finger_reach_m(g, wide, 0.06)
    assert g.tip_half_opening_m(wide) < low < tall <= float(np.max(finger_profile_m(g, wide)[:, 0]))


def test_a_pile_near_a_wall_keeps_its_opening_and_moves_in(cell: CellSpec) -> None:
    """Three touching cookies seen as one 11 cm blob 5 cm off the pan's centre along its long
    side: the wide-open fingers would meet the wall there, so the grasp moves toward the
    centre by less than the opening's margin rather than narrowing onto the cookies."""
    g, s = cell.gripper, PickSettings()
    pile = _round(-0.053, -0.04, 0.114)
    plan = plan_multi([pile], 0.0, g, s, BIN)
    assert plan.opening_m >= pile.length_m + 0.02  # the tips still come down beyond the pile
    shift = float(np.hypot(*(np.asarray(plan.centre_xy_m) - pile.centre_m[:2])))
    assert 0.0 < shift <= s.opening_margin_m
    assert plan.centre_xy_m[0] > pile.centre_m[0]  # toward the centre (the wall is at -x)


class _ShelfArm:
    """An arm whose moves are refused above ``ceiling_z_m`` (a shelf over the tilted hand)."""

    def __init__(self, ceiling_z_m: float) -> None:
        self.ceiling_z_m = ceiling_z_m
        self.T = np.eye(4)
        self.T[2, 3] = BIN.floor_z_m + 0.01

    def tcp_pose(self) -> np.ndarray:
        return self.T.copy()

    def move_linear(self, T: np.ndarray, speed_m_s: float | None = None) -> str:
        if T[2, 3] > self.ceiling_z_m:
            raise MotionRejected(f"the planned path hits shelf_high at z = {T[2, 3]:.3f}")
        self.T = T.copy()
        return "done"

    move_to_pose = move_linear


def test_a_lift_under_a_shelf_goes_as_high_as_it_is_clear() -> None:
    s = PickSettings()
    arm = _ShelfArm(ceiling_z_m=0.115)
    lift(arm, BIN, s)  # type: ignore[arg-type]
    assert BIN.wall_height_m + 0.03 <= arm.T[2, 3] <= 0.115
    assert arm.T[2, 3] > 0.115 - 0.02  # the highest step below the shelf
    with pytest.raises(MotionRejected):  # no room even above the walls: refused, not faked
        lift(_ShelfArm(ceiling_z_m=0.05), BIN, s)  # type: ignore[arg-type]


def _by_wall(x: float, y: float, n_in: tuple[float, float], d: float = 0.034) -> Sighting:
    det = FoodDetection((0.0, 0.0), (x, y), d, d, 0.0, 0.01, d * d)
    return Sighting(np.array([x, y, 0.015]), None, d, d, 0.01, np.array([*n_in, 0.0]), det)


@pytest.mark.parametrize(
    ("x", "y", "n_in"),
    [
        (0.109, -0.0915, (0.0, 1.0)),  # 2.9 cm from the -y wall, 4.1 cm from the +x wall
        (0.125, 0.0935, (-1.0, 0.0)),  # deep in the +x +y corner
        (-0.13, -0.10, (1.0, 0.0)),
        (0.0, 0.10, (0.0, -1.0)),  # mid-wall
    ],
)
def test_a_wall_grasp_by_a_corner_keeps_the_scoops_off_the_side_wall(
    cell: CellSpec, x: float, y: float, n_in: tuple[float, float]
) -> None:
    """The slide runs beside an item in a corner, far enough from the side wall for the
    fingers' width (a scoop on the side wall's rim slid over the item: 0 of 5 such picks in a
    day of orders), and never so far that the item is not mostly on the scoop."""
    g = cell.gripper
    s = _by_wall(x, y, n_in)
    plan = plan_wall(s, 0.0, g, PickSettings(), BIN)
    along = np.array([-n_in[1], n_in[0]])  # the wall's direction
    half_room = BIN.half_size_m[0] if abs(along[0]) > 0.5 else BIN.half_size_m[1]
    item_u = float(s.centre_m[:2] @ along)
    plan_u = float(np.asarray(plan.centre_xy_m) @ along)
    most_off = g.scoop_width_m / 2 - s.length_m / 4  # ¾ of the item on the scoop
    item_off = abs(plan_u - item_u)
    assert item_off <= most_off + 1e-9
    if half_room - abs(item_u) >= finger_half_width_m(g) + 0.006:
        assert item_off == 0.0  # mid-wall: straight at the item
    else:
        clear = half_room - abs(plan_u) >= finger_half_width_m(g) - 1e-9
        assert clear or item_off >= most_off - 1e-9
        assert abs(plan_u) < abs(item_u)  # away from the side wall


def test_a_target_that_failed_is_passed_over_while_others_remain(cell: CellSpec) -> None:
    """The same target grasp on the same item fails the same way: after a failure the next
    attempt takes another item; when every item has failed, the cheapest again."""
    items = [_round(-0.08, 0.0), _round(0.0, 0.0), _round(0.08, 0.0)]
    g, ps = cell.gripper, PickSettings()
    _, first = best_target_plan(items, 0.0, g, ps, BIN)
    _, second = best_target_plan(items, 0.0, g, ps, BIN, [first.centre_m[:2]])
    assert second is not first
    _, third = best_target_plan(items, 0.0, g, ps, BIN, [first.centre_m[:2], second.centre_m[:2]])
    assert third not in (first, second)
    _, again = best_target_plan(items, 0.0, g, ps, BIN, [i.centre_m[:2] for i in items])
    assert again is first


def test_food_goes_back_alone_where_a_top_grasp_fits() -> None:
    """What is let go back into a source lands within the top-grasp radius, as far from the
    items there as that allows (dropped on them, two meatballs made a pile that was taken whole
    and put back again, three times over); at the centre when the source looked empty."""
    assert free_drop_xy_m(BIN, [], 0.06) == (0.0, 0.0)
    seen = [_round(0.0, 0.0), _round(0.05, 0.02), _round(-0.03, -0.04)]
    x, y = free_drop_xy_m(BIN, seen, 0.06)
    assert math.hypot(x, y) <= 0.06 + 1e-9
    nearest = min(math.hypot(x - s.centre_m[0], y - s.centre_m[1]) for s in seen)
    assert nearest >= 0.05  # the best spot of the disc here is ≥ 5 cm from every item
    assert (
        nearest
        >= max(
            min(math.hypot(px - s.centre_m[0], py - s.centre_m[1]) for s in seen)
            for px, py in [(0.06, 0.0), (-0.06, 0.0), (0.0, 0.06), (0.0, -0.06)]
        )
        - 0.01
    )


def test_a_row_of_touching_items_is_seen_as_its_items() -> None:
    """Two touching meatballs seen as one outline (6.9 × 3.45 cm along 30°) become two
    sightings 3.45 cm apart on that axis, each one meatball in size, each with its own nearest
    wall; a compact heap (no long axis) or a single item stays as seen."""
    d = 0.0345
    yaw = math.radians(30)
    det = FoodDetection((0.0, 0.0), (0.1, 0.05), 2 * d, d, yaw, 0.01, 2 * d * d)
    pile = Sighting(np.array([0.1, 0.05, 0.015]), yaw, 2 * d, d, 0.01, np.array([-1.0, 0.0, 0.0]), det)
    parts = split_pile(pile, 2, d, d, BIN)
    assert len(parts) == 2
    gap = parts[1].centre_m[:2] - parts[0].centre_m[:2]
    assert np.hypot(*gap) == pytest.approx(d, abs=1e-9)
    assert math.atan2(gap[1], gap[0]) == pytest.approx(yaw, abs=1e-9)
    assert np.allclose((parts[0].centre_m + parts[1].centre_m) / 2, pile.centre_m)
    assert all(p.length_m == d and p.long_axis_yaw_rad is None for p in parts)  # round items
    # the part nearer the +x wall of the 30 × 24 cm bin faces it
    far = max(parts, key=lambda p: p.centre_m[0])
    assert np.allclose(far.wall_normal_in[:2], (-1.0, 0.0))
    heap = Sighting(np.array([0.0, 0.0, 0.015]), None, 0.06, 0.06, 0.05, np.array([1.0, 0.0, 0.0]), det)
    assert split_pile(heap, 3, d, d, BIN) == [heap]
    assert split_pile(pile, 1, d, d, BIN) == [pile]


def test_soft_food_is_closed_on_and_pushed_gently(cell: CellSpec) -> None:
    """The closing effort squeezes soft food with at most 70 % of its damage force — torque
    over the shorter of the finger's levers: a load resting on the scoop (the drop plus half
    the scoop's depth) and a pinch along the closing axis (the pivot's height above where the
    plates touch the item's side) —, and a wall slide stops before half of it; firm food
    keeps the settings, which are never exceeded."""
    base = PickSettings()
    g = cell.gripper

    def squeeze_n(effort: float, contact_height_m: float) -> float:
        lever_m = min(g.finger_drop_m + g.scoop_depth_m / 2, g.finger_drop_m - contact_height_m)
        return effort * g.servo.stall_torque_nm / g.tendon_ratio / lever_m

    firm = gentle_pick_settings(base, 40.0, g)
    assert firm.close_effort == base.close_effort and firm.wall_floor_stop_n == base.wall_floor_stop_n
    soft = gentle_pick_settings(base, 5.0, g)
    assert squeeze_n(soft.close_effort, 0.0) == pytest.approx(0.7 * 5.0)
    assert soft.close_effort < base.close_effort and soft.wall_floor_stop_n == 2.5
    assert gentle_pick_settings(base, 7.0, g).wall_floor_stop_n == 3.5
    # A brick pinched at its top edge 24 mm up presses on a shorter lever still: a gentler
    # close in proportion, the same squeeze.
    brick = gentle_pick_settings(base, 5.0, g, side_contact_height_m=0.024)
    assert squeeze_n(brick.close_effort, 0.024) == pytest.approx(0.7 * 5.0)
    assert brick.close_effort < soft.close_effort


def _bar(x: float, y: float, length: float, width: float, yaw: float) -> Sighting:
    det = FoodDetection((0.0, 0.0), (x, y), length, width, yaw, 0.05, length * width)
    return Sighting(np.array([x, y, 0.01]), yaw, length, width, 0.05, np.array([1.0, 0.0, 0.0]), det)


def _extent_along(s: Sighting, yaw: float) -> float:
    a = s.long_axis_yaw_rad - yaw
    return abs(math.cos(a)) * s.length_m + abs(math.sin(a)) * s.width_m


def test_a_target_longer_than_the_flat_opening_lies_between_the_open_tips(cell: CellSpec) -> None:
    """A 92 x 38 mm brick between two others lying side by side 30 mm apart (the trials'
    target layout): whichever way the grasp closes, the open tips come down beyond the brick's
    ends (wider than the tips' flat sweep if need be) and the scoops' width spans it — a tip
    landing on its end squeezes the brick instead of scooping it."""
    g, s = cell.gripper, PickSettings()
    for yaw in (0.0, 0.7, 2.0):
        across = np.array([-math.sin(yaw), math.cos(yaw)])
        target = _bar(0.0, 0.0, 0.092, 0.038, yaw)
        others = [_bar(*(k * 0.068 * across), 0.092, 0.038, yaw) for k in (-1, 1)]
        plan, _ = plan_target(target, others, 0.0, g, s, BIN)
        assert _extent_along(target, plan.yaw_rad) + 2 * s.target_side_margin_m <= plan.opening_m
        assert _extent_along(target, plan.yaw_rad + math.pi / 2) <= g.scoop_width_m


def test_a_row_of_items_seen_as_one_outline_is_grasped_along_the_row(cell: CellSpec) -> None:
    """Three 58 x 32 mm bricks side by side make one 105 x 58 mm outline: across the row the
    scoops (100 mm wide) would come down with their side walls on the outer bricks, so the
    grasp closes along the row, opened beyond it, the bricks' lengths across the scoops'
    width."""
    g, s = cell.gripper, PickSettings()
    big = SourceContainer("pan", (0.0, 0.0), 0.0, (0.25, 0.25), 0.0, (0.9, 0.9, 0.9), 0.05)
    for yaw in (0.0, 0.6):
        pile = _bar(0.0, 0.0, 0.105, 0.058, yaw)
        plan = plan_multi([pile], 0.0, g, s, big, item_long_m=0.058)
        assert _extent_along(pile, plan.yaw_rad + math.pi / 2) <= g.scoop_width_m
        assert plan.opening_m >= _extent_along(pile, plan.yaw_rad) + 0.01
        # Three 100 mm sticks side by side (a 102 x 40 mm outline) are no row: their lengths
        # stay along the scoops' width, as one stick's would, pressed between the side walls.
        sticks = _bar(0.0, 0.0, 0.102, 0.040, yaw)
        plan = plan_multi([sticks], 0.0, g, s, big, item_long_m=0.100)
        assert abs(math.sin(plan.yaw_rad - yaw)) == pytest.approx(1.0, abs=1e-6)
