"""The SSG grasp's model-based rules on heightmaps (thesis ch. 5.2.2): where the scoop's tip
goes down, which pixels are the object to take, and how the fingers' dovetails turn."""

from __future__ import annotations

import math

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st

from scoopcell.planners.declutter.actions import heading
from scoopcell.planners.declutter.heightmap import Heightmap, WorkspaceSpec
from scoopcell.planners.declutter.ssg_rules import (
    SsgGraspRules,
    extent_ahead_m,
    finger_dovetails,
    fingertip_points_H,
    free_table_behind_m,
    grasp_frame,
    grasp_tip,
    object_at,
    shallow_slide_m,
)
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec

WS = WorkspaceSpec()
SPEC = SoftScoopGripperSpec()
RULES = SsgGraspRules()


def scene(*boxes: tuple[float, float, float, float, float]) -> Heightmap:
    """A heightmap of axis-aligned boxes (centre x, y, half x, half y, height; world, m)."""
    h = np.zeros((WS.pixels, WS.pixels), np.float32)
    rows, cols = np.indices(h.shape)
    x0, y0 = WS.origin_xy_m
    x = x0 + (cols + 0.5) * WS.resolution_m
    y = y0 + (rows + 0.5) * WS.resolution_m
    for cx, cy, hx, hy, z in boxes:
        inside = (np.abs(x - cx) <= hx) & (np.abs(y - cy) <= hy)
        h[inside] = np.maximum(h[inside], z)
    return Heightmap(np.zeros((*h.shape, 3), np.uint8), h, WS)


def height_at(hm: Heightmap, xy: np.ndarray) -> float:
    r, c = WS.world_to_pixel(xy)
    return float(hm.height_m[r, c])


@settings(max_examples=40, deadline=None)
@given(
    half_len_m=st.floats(0.01, 0.07),
    half_wid_m=st.floats(0.01, 0.05),
    k=st.integers(0, 15),
)
def test_the_tip_goes_down_on_free_table_just_past_the_objects_edge(
    half_len_m: float, half_wid_m: float, k: int
) -> None:
    """Whatever the object's size and the heading, the tip lands on the table behind the
    object, not on its top, and no farther than the margin and a band past its edge."""
    cx, cy = WS.centre_xy_m
    hm = scene((cx, cy, half_len_m, half_wid_m, 0.05))
    yaw = k * math.pi / 8
    point = np.array([cx, cy, 0.05])
    tip, _alpha = grasp_tip(hm, point, yaw, SPEC, RULES)
    assert height_at(hm, tip[:2]) == 0.0
    d = heading(yaw)
    # the box's extent along −β from its centre
    edge = abs(d[0]) * half_len_m + abs(d[1]) * half_wid_m
    behind = float(np.dot(point[:2] - tip[:2], d))
    assert edge - 0.005 <= behind <= edge + RULES.tip_margin_m + RULES.tip_band_m + 2 * WS.resolution_m


def test_on_free_table_the_tip_goes_down_at_the_point() -> None:
    cx, cy = WS.centre_xy_m
    hm = scene((cx + 0.1, cy, 0.02, 0.02, 0.05))
    assert free_table_behind_m(hm, np.array([cx, cy, 0.0]), 0.0, SPEC, RULES) == 0.0


def test_an_object_longer_than_the_search_gets_the_fixed_offset() -> None:
    """No free table within reach behind the point: the tip goes the fixed distance behind."""
    cx, cy = WS.centre_xy_m
    hm = scene((cx, cy, 0.14, 0.05, 0.04))
    point = np.array([cx + 0.12, cy, 0.04])  # 26 cm of object behind it
    assert free_table_behind_m(hm, point, 0.0, SPEC, RULES) is None
    tip, alpha = grasp_tip(hm, point, 0.0, SPEC, RULES)
    assert alpha > RULES.tilted_rad  # cluttered behind: steep
    assert tip[0] < point[0]


def test_the_object_at_the_point_is_split_from_a_taller_neighbour() -> None:
    cx, cy = WS.centre_xy_m
    hm = scene((cx, cy, 0.02, 0.02, 0.03), (cx + 0.05, cy, 0.03, 0.03, 0.09))
    region = object_at(hm, np.array([cx, cy]), RULES)
    _rows, cols = np.nonzero(region)
    x = WS.origin_xy_m[0] + (cols + 0.5) * WS.resolution_m
    assert region.sum() > 0
    assert x.max() < cx + 0.03  # none of the neighbour beyond the step
    assert not object_at(hm, np.array([cx - 0.1, cy]), RULES).any()  # free table: nothing


def test_fingers_turn_in_on_a_narrow_object_and_away_from_a_neighbour() -> None:
    cx, cy = WS.centre_xy_m
    point = np.array([cx, cy, 0.04])
    narrow = scene((cx, cy, 0.02, 0.015, 0.04))
    tip, alpha = grasp_tip(narrow, point, 0.0, SPEC, RULES)
    T = grasp_frame(tip, 0.0, alpha, SPEC)
    r, lft = finger_dovetails(narrow, T, SPEC, RULES, object_at(narrow, point, RULES), 0.0)
    assert r < 0 < lft  # both tips aimed inward, at the object
    wide = scene((cx, cy, 0.02, 0.045, 0.04))
    tip, alpha = grasp_tip(wide, point, 0.0, SPEC, RULES)
    T = grasp_frame(tip, 0.0, alpha, SPEC)
    assert finger_dovetails(wide, T, SPEC, RULES, object_at(wide, point, RULES), 0.0) == (0.0, 0.0)
    # a tall neighbour where the right finger's extended tip comes down: that finger turns out
    tip_H = fingertip_points_H(SPEC, "r", 0.0)[0]
    fingertip = T[:3, :3] @ tip_H + T[:3, 3]
    crowded = scene((cx, cy, 0.02, 0.045, 0.04), (fingertip[0], fingertip[1] + 0.01, 0.015, 0.015, 0.12))
    r, lft = finger_dovetails(crowded, T, SPEC, RULES, object_at(crowded, point, RULES), 0.0)
    assert r > 0 and lft == 0.0


def test_a_low_object_gets_the_shallow_scoop_a_tall_one_the_tilted_and_clutter_the_steep() -> None:
    """The inclination follows the object's top on the heightmap: a lying box (28 mm) is
    taken nearly flat, a standing cup (70 mm) at 45°; with a tall neighbour behind the tip
    neither tilted scoop comes down clear, and the scoop goes steep."""
    cx, cy = WS.centre_xy_m
    point_low = np.array([cx, cy, 0.028])
    _, alpha = grasp_tip(scene((cx, cy, 0.04, 0.035, 0.028)), point_low, 0.0, SPEC, RULES)
    assert alpha == RULES.shallow_rad
    point_tall = np.array([cx, cy, 0.07])
    _, alpha = grasp_tip(scene((cx, cy, 0.035, 0.035, 0.07)), point_tall, 0.0, SPEC, RULES)
    assert alpha == RULES.tilted_rad
    # a 12 cm neighbour just behind where the tip lands behind the low box
    crowded = scene((cx, cy, 0.04, 0.035, 0.028), (cx - 0.09, cy, 0.02, 0.05, 0.12))
    tip, alpha = grasp_tip(crowded, point_low, 0.0, SPEC, RULES)
    assert height_at(crowded, tip[:2]) == 0.0  # still on the free table past the edge
    assert alpha == RULES.orthogonal_rad


def test_a_point_on_a_cups_steep_side_is_the_cup_and_gets_the_tilted_scoop() -> None:
    """Seen from above, a cup's side is all steps: a pixel on it belongs to the cup (not to free
    table), so the cup's top decides the inclination, not the rim pixel's blurred height."""
    cx, cy = WS.centre_xy_m
    cup = scene((cx, cy, 0.035, 0.035, 0.09))
    rows, cols = np.indices(cup.height_m.shape)
    r0, c0 = WS.world_to_pixel(np.array([cx, cy]))
    ring = (
        (np.abs(rows - r0) <= 11)
        & (np.abs(cols - c0) <= 11)
        & ~((np.abs(rows - r0) <= 9) & (np.abs(cols - c0) <= 9))
    )
    h = cup.height_m.copy()
    h[ring] = np.where((rows + cols)[ring] % 2 == 0, 0.09, 0.012)  # a rim of 8 cm steps
    h[(np.abs(rows - r0) <= 9) & (np.abs(cols - c0) <= 9)] = 0.012  # the cup's inside, seen low
    rim = Heightmap(cup.color, h, WS)
    point = WS.pixel_to_world(r0, c0 - 10, 0.012)
    region = object_at(rim, point, RULES)
    assert region.sum() > 50 and float(rim.height_m[region].max()) == np.float32(0.09)
    _, alpha = grasp_tip(rim, point, 0.0, SPEC, RULES)
    assert alpha != RULES.shallow_rad


@settings(max_examples=30, deadline=None)
@given(half_len_m=st.floats(0.02, 0.06), offset=st.floats(-0.9, 0.9))
def test_a_shallow_slide_goes_under_a_low_object_to_near_its_far_side(
    half_len_m: float, offset: float
) -> None:
    """Wherever on the low box the point lies, the shallow scoop's tip ends the slide just short
    of the box's far side (along β), not short of the point."""
    cx, cy = WS.centre_xy_m
    box = scene((cx, cy, half_len_m, 0.03, 0.025))
    point = np.array([cx + offset * half_len_m, cy, 0.025])
    tip, alpha = grasp_tip(box, point, 0.0, SPEC, RULES)
    assert alpha == RULES.shallow_rad
    region = object_at(box, point, RULES)
    ahead = extent_ahead_m(box, region, point, 0.0)
    slide = shallow_slide_m(tip, point, 0.0, ahead, 0.02, SPEC, RULES)
    tip_end_x = tip[0] + slide
    far_x = cx + half_len_m
    assert far_x - RULES.shallow_far_margin_m - 0.01 <= tip_end_x <= far_x
