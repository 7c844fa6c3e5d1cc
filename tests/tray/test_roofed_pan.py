"""The middle pan under a shelf board (thesis Fig. 8.1): the cell finds the board over it,
reaches its open side with the pipe tilted in, and the tilted palm camera locates what lies
on its floor."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from scoopcell.app.config.loading import load_cell
from scoopcell.app.tray.run import tray_cell
from scoopcell.behaviors.tray.pick_skills import PickSettings
from scoopcell.behaviors.tray.reach_in import reach_in_scan_pose, reach_in_staging_pose
from scoopcell.behaviors.tray.scan import scan_source
from scoopcell.planners.tray.cell_spec import ItemCatalogue
from scoopcell.sim_cell.tray.cell import build_sim_cell

ROOFED = Path(__file__).resolve().parents[2] / "config" / "cells" / "dsg_ur5_roofed.yaml"


def test_the_board_over_the_middle_pan_is_found_and_its_open_side_faces_the_robot(items) -> None:
    sources = tray_cell(load_cell(ROOFED), items).sources
    mid = sources["bin_mid_shelf"]
    assert mid.roofed and mid.roof_z_m == pytest.approx(0.425)  # 28 cm over the pan's floor
    assert mid.reach_in_xy == pytest.approx((0.0, 1.0), abs=1e-9)  # in along +y, away from the robot
    assert mid.roof_edge_in_m == pytest.approx(-0.12)  # the board's edge over the pan's front wall
    assert not sources["bin_table"].roofed and not sources["bin_top_shelf"].roofed


def test_the_tilted_palm_camera_locates_food_under_the_board_within_5_mm(
    items: ItemCatalogue, tmp_path: Path
) -> None:
    """From the open side, tilted in by 35°, the camera sees the floor obliquely; its picture
    is re-sampled to a top-down view before the detection."""
    cell = load_cell(ROOFED)
    src = tray_cell(cell, items).sources["bin_mid_shelf"]
    sim = build_sim_cell(cell, items, seed=0, cache_dir=tmp_path / "models")
    truth = [(-0.06, 0.61), (0.11, 0.70), (0.0, 0.66)]
    try:
        for xy in truth:
            sim.world.spawn("meatball", xy, src.floor_z_m, 0.0)
        sim.world.advance(0.5)
        settings = PickSettings()
        assert sim.arm.move_to_pose(reach_in_staging_pose(src, settings)).status == "done"
        assert sim.arm.move_to_pose(reach_in_scan_pose(src, settings)).status == "done"
        tool_z = sim.arm.tcp_pose()[:3, 2]
        assert math.degrees(math.acos(-tool_z[2])) == pytest.approx(35.0, abs=0.5)
        g = cell.gripper
        sim.gripper.open(2.0 * g.tip_half_opening_m(g.max_open_rad))
        seen = scan_source(
            sim.camera, sim.arm.tcp_pose(), g.T_tcp_camera(), src, items.get("meatball").height_m
        )
    finally:
        sim.close()
    assert len(seen) == 3
    for x, y in truth:
        nearest = min(float(np.hypot(s.centre_m[0] - x, s.centre_m[1] - y)) for s in seen)
        assert nearest < 0.005
