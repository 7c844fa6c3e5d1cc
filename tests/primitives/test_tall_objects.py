"""A box standing taller than the SSG's extended fingers, slid under from the table as a
strategy-B primitive puts the scoop: with the fingers straight their tips meet its side and
push it over; curled against the palm, pushed on until it stands on the scoop, not squeezed by
the closing scoop and tipped back before it leaves the table, it is carried to the drop-off."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import pytest

from scoopcell.app.cli import primitives_bench
from scoopcell.app.primitives.demonstrator import SyntheticUser, UserStyle
from tests.conftest import ROOT

CELL = ROOT / "config/cells/ssg_ur5_primitives.yaml"
OBJECTS = ROOT / "config/objects/primitives_test.yaml"
STYLE = UserStyle("steady", 0.0, 0.0, 0.003, math.radians(1.0), 0.1, 0.09, 0.01)


def _grasp_blue_box(user: SyntheticUser | None = None) -> primitives_bench.BenchGrasp:
    """The 75 × 120 × 150 mm, 91 g box, strategy B along its short side, turned 30°, recorded."""
    return primitives_bench.grasp_on_bench(
        CELL,
        OBJECTS,
        "blue_box",
        primitives_bench.Placement(0.0, 0.0, math.radians(30.0)),
        user or SyntheticUser(STYLE, "B", 0.0, seed=1),
        seed=1,
        fps=25.0,
    )


def test_a_tall_box_is_carried_on_curled_fingers_and_toppled_by_straight_ones(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    user = SyntheticUser(STYLE, "B", 0.0, seed=1)
    g = _grasp_blue_box(user)
    assert g.report.outcome == "done" and g.report.held_at_dropoff
    assert g.report.frame is not None and g.report.frame.lwh_m[2] > 0.14  # seen standing
    # The demonstration's pre-grasp is where the user's path ended, not 4 cm on where the
    # executor's slide pushed the box to.
    assert g.episode is not None and user.pregrasp is not None
    along_m = float(np.linalg.norm(g.episode.pregrasp[:2] - user.pregrasp[:2]))
    assert along_m < 0.015

    # The same grasp with the fingers' underside taken as higher than the box: nothing is tall.
    settings = primitives_bench.grasp_settings

    def fingers_above_everything(*args: Any, **kwargs: Any) -> Any:
        return dataclasses.replace(settings(*args, **kwargs), finger_underside_m=1.0)

    monkeypatch.setattr(primitives_bench, "grasp_settings", fingers_above_everything)
    straight = _grasp_blue_box()
    assert straight.report.outcome == "failed" and straight.report.held_at_dropoff is False
