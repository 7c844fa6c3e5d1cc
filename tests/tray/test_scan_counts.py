"""The palm camera's item counts on rendered pans: a tall or thin item off the camera's nadir
shows its side as well as its top, and must still count as one."""

from __future__ import annotations

from pathlib import Path

import pytest

from scoopcell.app.tray.run import source_container
from scoopcell.behaviors.top_down import T_world_tcp_down
from scoopcell.behaviors.tray.scan import scan_source
from scoopcell.behaviors.tray.strategy_choice import item_count
from scoopcell.planners.tray.cell_spec import CellSpec, ItemCatalogue, ItemSpec
from scoopcell.sim_cell.tray.cell import build_sim_cell

BRICK = {"shape": "box", "size_m": (0.040, 0.040, 0.025), "colour_rgb": (90, 55, 30)}
STICK = {"shape": "box", "size_m": (0.100, 0.012, 0.010), "colour_rgb": (120, 180, 80)}


def _counts(cell: CellSpec, items: ItemCatalogue, shape: dict, placed: list, tmp_path: Path) -> list[int]:
    """Item counts of each outline the scan of bin_table sees with ``placed`` items
    (offset from the pan's centre in m, yaw in rad) of one made-up ``shape`` in it."""
    spec: ItemSpec = items.items["sausage"].model_copy(update=shape)
    catalogue = ItemCatalogue(items={**items.items, "made_up": spec})
    sim = build_sim_cell(cell, catalogue, seed=0, cache_dir=tmp_path / "models")
    try:
        src = source_container(cell.container("bin_table"))
        fx, fy, fz = cell.container("bin_table").pose.xyz_m
        for (dx, dy), yaw in placed:
            sim.world.spawn("made_up", (fx + dx, fy + dy), fz, yaw)
        sim.world.advance(0.5)
        scan = T_world_tcp_down((*src.centre_xy_m, src.floor_z_m + 0.17), src.long_axis_yaw_rad)
        sim.arm.move_to_pose(scan)
        g = cell.gripper
        sim.gripper.open(2.0 * g.tip_half_opening_m(g.max_open_rad))  # the camera looks between them
        sightings = scan_source(
            sim.camera, sim.arm.tcp_pose(), cell.gripper.T_tcp_camera(), src, spec.height_m
        )
    finally:
        sim.close()
    return sorted(item_count(s.detection, spec.top_area_m2, spec.footprint_box_m2) for s in sightings)


@pytest.mark.parametrize(
    ("shape", "placed", "expected"),
    [
        # A lone brick by a side wall and one by the far wall: each one item.
        (BRICK, [((0.11, 0.0), 0.0), ((-0.03, -0.09), 0.3)], [1, 1]),
        # Sticks along two walls, 10-13 cm off the nadir: one each (it was counted two, and the cell then
        # ran a target grasp to separate it from a neighbour that was not there).
        (STICK, [((-0.03, 0.103), 0.0), ((-0.13, -0.03), 1.5708)], [1, 1]),
        # Two sticks 6 mm apart, seen as one outline: two (the outline's hull spans the gap;
        # it was counted three, and the third stick left out of a three-item grasp).
        (STICK, [((0.0, 0.05), 0.0), ((0.0, 0.068), 0.0)], [2]),
        # Two bricks side by side near a wall still count two.
        (BRICK, [((0.06, 0.07), 0.0), ((0.1005, 0.07), 0.0)], [2]),
    ],
)
def test_a_tall_or_thin_item_off_the_nadir_counts_as_one(
    cell: CellSpec, items: ItemCatalogue, tmp_path: Path, shape: dict, placed: list, expected: list[int]
) -> None:
    assert _counts(cell, items, shape, placed, tmp_path) == expected
