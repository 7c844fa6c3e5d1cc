"""The containers as boxes: a bowl's and a glass's flared walls lean outward all the way round."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from planners.cell_geometry import container_boxes
from planners.cell_spec import CellSpec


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
