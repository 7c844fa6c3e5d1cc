"""Food bodies as the simulation builds them: a box's edges are rounded like food's."""

from __future__ import annotations

import math

import numpy as np
import pytest
from pydantic import ValidationError

from scoopcell.planners.tray.cell_spec import ItemSpec
from scoopcell.sim_cell.tray.food import rounded_box_vertices

BOX = {
    "shape": "box",
    "size_m": [0.04, 0.03, 0.02],
    "mass_kg": 0.02,
    "lateral_friction": 0.6,
    "compliance": {"contact_stiffness_n_m": 1e4, "contact_damping_n_s_m": 30.0, "damage_force_n": 10.0},
    "colour_rgb": [90, 55, 30],
}


def test_a_box_is_rounded_by_2_mm_unless_told_and_never_past_half_its_side() -> None:
    assert ItemSpec.model_validate(BOX).edge_rounding_m == pytest.approx(0.002)
    thin = ItemSpec.model_validate({**BOX, "size_m": [0.04, 0.03, 0.005]})
    assert thin.edge_rounding_m == pytest.approx(0.001)  # a fifth of its 5 mm
    assert ItemSpec.model_validate({**BOX, "edge_radius_m": 0.0}).edge_rounding_m == 0.0
    with pytest.raises(ValidationError, match="half of the box's smallest side"):
        ItemSpec.model_validate({**BOX, "edge_radius_m": 0.011})


def test_the_rounded_box_keeps_its_size_and_loses_its_sharp_edges() -> None:
    size, e = (0.04, 0.03, 0.02), 0.003
    v = rounded_box_vertices(size, e)
    assert np.allclose(v.max(axis=0) - v.min(axis=0), size, atol=1e-9)
    # No vertex near a sharp corner: a rounded corner stays at least e·(√3 − 1) from it.
    corner = np.array(size) / 2
    assert np.min(np.linalg.norm(v - corner, axis=1)) >= e * (math.sqrt(3) - 1) - 1e-9
