"""The ch. 8.2.3 strategy rules on the default cell's containers and on made-up detections."""

from __future__ import annotations

import math

import pytest

from scoopcell.behaviors.tray.strategy_choice import (
    choose_pick,
    choose_place,
    free_threshold_m,
    item_count,
    scoop_opening_m,
)
from scoopcell.planners.tray.cell_spec import CellSpec
from scoopcell.vision.food_detection import FoodDetection


def _det(x: float, y: float, length: float = 0.03, width: float = 0.03) -> FoodDetection:
    return FoodDetection((0.0, 0.0), (x, y), length, width, 0.0, 0.05, length * width)


def test_place_strategy_follows_the_container(cell: CellSpec) -> None:
    g = cell.gripper
    assert choose_place(cell.container("plate"), g) == "floor"
    assert choose_place(cell.container("bowl"), g) == "both_walls"
    assert choose_place(cell.container("glass"), g) == "over_rim"


def test_free_or_wall_by_the_thesis_threshold() -> None:
    thr = free_threshold_m(0.30, 0.17)
    assert thr == pytest.approx(0.065)
    assert choose_pick([_det(0.03, 0.02)], 1, 0.30, 0.17).strategy == "free"
    wall = choose_pick([_det(0.10, 0.0)], 1, 0.30, 0.17)
    assert wall.strategy == "wall" and "beyond" in wall.reason


def test_target_among_several_and_several_together() -> None:
    spread = [_det(-0.08, 0.0), _det(0.0, 0.0), _det(0.09, 0.05)]
    t = choose_pick(spread, 1, 0.30, 0.17)
    assert t.strategy == "target" and t.items[0].centre_m == (0.09, 0.05)  # the loneliest one
    close = [_det(0.0, 0.0), _det(0.035, 0.0), _det(0.0, 0.035), _det(-0.10, 0.08)]
    m = choose_pick(close, 3, 0.30, 0.17)
    assert m.strategy == "multi" and len(m.items) == 3
    assert (-0.10, 0.08) not in [d.centre_m for d in m.items]
    far = [_det(-0.10, 0.0), _det(0.10, 0.0), _det(0.0, 0.09)]
    assert choose_pick(far, 3, 0.30, 0.17).strategy == "target"  # too spread for one grasp


def test_opening_follows_the_item_within_the_flat_sweep(cell: CellSpec) -> None:
    g = cell.gripper
    assert scoop_opening_m(0.03, 0.015, g) == pytest.approx(0.06)
    assert scoop_opening_m(0.30, 0.015, g) == pytest.approx(2 * g.tip_half_opening_m(g.flat_sweep_rad))
    with pytest.raises(ValueError):
        choose_pick([], 1, 0.3, 0.17)


def test_touching_round_items_are_counted_by_their_hull_not_their_area_sum() -> None:
    """Two touching 5 cm cookies outline as a stadium (the hull bridges them): 44.6 cm², which
    one cookie's 19.6 cm² would call 2.3 — and, 24 % larger as the camera saw it, three. Each
    item beyond the first adds about its footprint square (25 cm²)."""
    r = 0.025
    one, box = math.pi * r * r, (2 * r) ** 2
    pair = math.pi * r * r + 2 * r * 2 * r  # two touching discs' convex hull
    triangle = math.pi * r * r + 3 * (2 * r * r) + math.sqrt(3) * r * r  # three, each touching two

    def det(area: float) -> FoodDetection:
        return FoodDetection((0.0, 0.0), (0.0, 0.0), 0.1, 0.05, 0.0, 0.05, area)

    assert item_count(det(one * 1.1), one, box) == 1
    assert item_count(det(pair * 1.24), one, box) == 2
    assert round(pair * 1.24 / one) == 3  # what dividing by one cookie's area said
    assert item_count(det(triangle * 1.1), one, box) == 3
    assert item_count(det(one * 2.0), one) == 2  # without a footprint: a multiple of the outline
