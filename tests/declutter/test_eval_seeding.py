"""Each evaluation run has its own seed: a run goes the same way whichever worker runs it and
whatever ran before it there, and two runs of a case are two draws of the camera's noise (two
workers started alike once ran the same runs twice)."""

from __future__ import annotations

import numpy as np

from scoopcell.app.config.objects import load_object_set
from scoopcell.app.declutter.config import load_cell
from scoopcell.app.declutter.evaluate import run_seed
from scoopcell.app.declutter.session import DeclutterSession
from tests.conftest import ROOT


def test_a_run_seed_fixes_the_cameras_noise_whatever_came_before() -> None:
    seeds = {run_seed(0, c, k) for c in range(4) for k in range(10)}
    assert len(seeds) == 40 and run_seed(0, 1, 2) == run_seed(0, 1, 2) != run_seed(1, 1, 2)
    session = DeclutterSession(
        load_cell(ROOT / "config/cells/ssg_iiwa_declutter.yaml"),
        load_object_set(ROOT / "config/objects/table_5_1.yaml"),
        seed=0,
    )
    try:
        session.drop_scene([session.objects["apple"]], np.random.default_rng(1))
        session.reseed(run_seed(0, 0, 3))
        first = session.observe().height_m
        session.observe()  # something else ran in between
        session.reseed(run_seed(0, 0, 3))
        again = session.observe().height_m
        session.reseed(run_seed(0, 0, 4))
        other = session.observe().height_m
    finally:
        session.close()
    np.testing.assert_array_equal(first, again)
    assert not np.array_equal(first, other)
