"""Which pick and place strategy to use (thesis ch. 8.2.3, Figs. 8.4 and 8.5), as pure rules.

Pick: (i) ``free`` — a single item away from the walls, top grasp on the container floor;
(ii) ``wall`` — a single item near a wall, slide the scoop down that wall under it;
(iii) ``target`` — one item among several, separate it with the scoops;
(iv) ``multi`` — several items close together, taken in one grasp.
The free/wall threshold follows the thesis: the distance of the item from the container
centre against a threshold from the container's longest side and the gripper's maximum
opening. Place: ``floor`` of a wide low container (plate), ``both_walls`` of a bowl, ``over_rim``
of a narrow glass, chosen from the container's geometry against the closed scoop plate's size.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

from scoopcell.planners.grippers.dsg import DoubleScoopGripperSpec
from scoopcell.planners.specs import ContainerSpec
from scoopcell.vision.food_detection import FoodDetection

PickStrategy = Literal["free", "wall", "target", "multi"]
PlaceStrategy = Literal["floor", "both_walls", "over_rim"]


@dataclass(frozen=True)
class PickChoice:
    """The chosen pick strategy, the detections it takes, and why."""

    strategy: PickStrategy
    items: tuple[FoodDetection, ...]
    reason: str


def free_threshold_m(container_longest_side_m: float, gripper_max_opening_m: float) -> float:
    """How far from the container centre an item may lie for a top grasp: the open gripper,
    centred on the item, must still fit inside the container's longest side."""
    return max(container_longest_side_m / 2.0 - gripper_max_opening_m / 2.0, 0.0)


def item_count(d: FoodDetection, item_area_m2: float | None, item_box_m2: float | None = None) -> int:
    """How many items one detection holds: touching items merge into one outline (its convex
    hull). Where the detection measured its own pixels, their area over one item's
    (``item_area_m2``): the hull also spans the gaps between items, so two sticks lying a few
    millimetres apart would count three. Else the outline, which is one item's outline and
    about its footprint rectangle (``item_box_m2``, default the outline) more for each further
    item — the hull bridges the gaps between round ones."""
    if not item_area_m2:
        return 1
    if d.own_area_m2 is not None:
        return max(1, round(d.own_area_m2 / item_area_m2))
    box = item_box_m2 or item_area_m2
    return max(1, 1 + round((d.area_m2 - item_area_m2) / box))


def choose_pick(
    detections: list[FoodDetection],
    wanted: int,
    container_longest_side_m: float,
    gripper_max_opening_m: float,
    item_area_m2: float | None = None,
    item_box_m2: float | None = None,
) -> PickChoice:
    """The pick strategy for taking ``wanted`` items from what the camera saw. With
    ``item_area_m2`` (one item's footprint seen from above) a large outline counts as several
    touching items.

    Raises ValueError when nothing was seen or ``wanted`` is not positive.
    """
    if wanted < 1:
        raise ValueError(f"wanted must be at least 1, got {wanted}")
    if not detections:
        raise ValueError("no item detected")
    thr = free_threshold_m(container_longest_side_m, gripper_max_opening_m)
    counts = {id(d): item_count(d, item_area_m2, item_box_m2) for d in detections}
    seen = sum(counts.values())
    if wanted >= 2 and seen >= 2:
        pile = max(detections, key=lambda d: counts[id(d)])
        if counts[id(pile)] >= min(wanted, seen) and pile.length_m <= gripper_max_opening_m:
            return PickChoice("multi", (pile,), f"{counts[id(pile)]} touching items, one grasp")
        group = _closest_group(detections, wanted)
        span = _span_m(group)
        if span <= gripper_max_opening_m:
            return PickChoice("multi", group, f"{len(group)} items within {span * 100:.1f} cm, one grasp")
    if len(detections) >= 2:
        # The item farthest from the others is the easiest to separate.
        target = max(detections, key=lambda d: min(_dist(d, o) for o in detections if o is not d))
        return PickChoice("target", (target,), f"1 of {len(detections)} items, separate it with the scoops")
    d = detections[0]
    r = math.hypot(*d.centre_m)
    if r <= thr:
        return PickChoice(
            "free", (d,), f"{r * 100:.1f} cm from the centre, within the {thr * 100:.1f} cm threshold"
        )
    return PickChoice(
        "wall", (d,), f"{r * 100:.1f} cm from the centre, beyond the {thr * 100:.1f} cm threshold"
    )


def _dist(a: FoodDetection, b: FoodDetection) -> float:
    return math.hypot(a.centre_m[0] - b.centre_m[0], a.centre_m[1] - b.centre_m[1])


def _span_m(group: tuple[FoodDetection, ...]) -> float:
    """Outer extent of a group: the largest centre distance plus the items' half lengths."""
    if len(group) == 1:
        return group[0].length_m
    return max(_dist(a, b) + (a.length_m + b.length_m) / 2 for a in group for b in group if a is not b)


def _closest_group(detections: list[FoodDetection], n: int) -> tuple[FoodDetection, ...]:
    """The ``n`` items (or all, if fewer) gathered most tightly around one of them."""
    n = min(n, len(detections))
    best: tuple[FoodDetection, ...] | None = None
    for seed in detections:
        group = tuple(sorted(detections, key=lambda d: _dist(seed, d))[:n])
        if best is None or _span_m(group) < _span_m(best):
            best = group
    assert best is not None
    return best


def scoop_opening_m(item_across_m: float, margin_m: float, gripper: DoubleScoopGripperSpec) -> float:
    """The tip opening for an item ``item_across_m`` wide across the closing direction, within
    the range over which the scoop tips run on the floor."""
    flat_max = 2.0 * gripper.tip_half_opening_m(gripper.flat_sweep_rad)
    return min(item_across_m + 2.0 * margin_m, flat_max)


def choose_place(container: ContainerSpec, gripper: DoubleScoopGripperSpec) -> PlaceStrategy:
    """Floor of a wide low container; both walls when the closed plate cannot reach the floor
    but spans the rim; over the rim when the container is narrower than a scoop."""
    plate_long = 2.0 * (gripper.scoop_depth_m + 0.001)
    plate_wide = gripper.scoop_width_m
    if container.kind == "box":
        sx, sy = container.inner_size_m or (0.0, 0.0)
        floor_fits = min(sx, sy) >= plate_wide and max(sx, sy) >= plate_long
        return "floor" if floor_fits else "over_rim"
    floor_d = container.inner_diameter_m or 0.0
    top_d = container.top_diameter_m or floor_d
    if floor_d >= math.hypot(plate_long, plate_wide) * 0.9 and container.wall_height_m <= 0.04:
        return "floor"
    if top_d >= plate_wide:
        return "both_walls"
    return "over_rim"
