"""The containers as boxes: a bowl's and a glass's flared walls lean outward all the way round."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from scoopcell.planners.cell_geometry import container_boxes
from scoopcell.planners.tray.cell_spec import CellSpec
from scoopcell.sim_cell.tray.cell import SimCell


def test_flared_walls_lean_outward_on_every_side(cell: CellSpec) -> None:
    for name in ("bowl", "glass"):
        spec = cell.container(name)
        r0, r1 = spec.inner_diameter_m / 2, spec.top_diameter_m / 2
        walls = container_boxes(spec)[1:]
        for half, centre, q in walls:
            R = Rotation.from_quat(q)
            radial = np.array([centre[0], centre[1], 0.0]) / math.hypot(centre[0], centre[1])
            up = R.apply([0.0, 0.0, half[2]])  # from the wall's centre to its top edge
            inner = -R.apply([half[0], 0.0, 0.0]) * np.sign(R.apply([1.0, 0.0, 0.0]) @ radial)
            top_inner, bottom_inner = centre + up + inner, centre - up + inner
            # The inner face runs from the floor diameter at the bottom to the rim's at the top.
            assert math.hypot(*bottom_inner[:2]) == pytest.approx(r0, abs=1.5e-3)
            assert math.hypot(*top_inner[:2]) == pytest.approx(r1, abs=1.5e-3)
            assert up @ radial > 0.0  # the top edge further out than the bottom


def test_the_simulated_glass_and_bowl_are_walled_all_the_way_round(sim: SimCell) -> None:
    """A ray from the axis outward hits the wall at every bearing (pybullet keeps only 16
    shapes of one compound: with 20 wall segments a quarter of the glass was open)."""
    bc = sim.world.bc
    for name in ("glass", "bowl", "plate"):
        spec = sim.world.cell.container(name)
        x, y, z = spec.pose.xyz_m
        r_mid = (spec.inner_diameter_m + spec.top_diameter_m) / 4
        for deg in range(0, 360, 5):
            a = math.radians(deg)
            reach = 2 * r_mid
            hit = bc.rayTest(
                [x, y, z + spec.wall_height_m / 2],
                [x + reach * math.cos(a), y + reach * math.sin(a), z + spec.wall_height_m / 2],
            )[0]
            assert hit[0] == sim.world.containers[name], f"{name}: no wall at {deg} degrees"
            assert hit[2] * reach == pytest.approx(r_mid, abs=4e-3)  # the plate: a steep flare
