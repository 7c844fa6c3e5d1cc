"""Evaluation runs: a run ends when the camera sees the table clear, and each has its own seed: a run goes the same way whichever worker runs it and
whatever ran before it there, and two runs of a case are two draws of the camera's noise (two
workers started alike once ran the same runs twice)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from scoopcell.app.config.objects import load_object_set
from scoopcell.app.declutter import evaluate
from scoopcell.app.declutter.config import load_cell
from scoopcell.app.declutter.evaluate import run_seed
from scoopcell.app.declutter.scenes import PlacedEntry, write_test_case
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


def test_a_run_ends_when_what_is_left_lies_beyond_the_cameras_map(tmp_path: Path) -> None:
    """An object just past the heightmap's edge (still over the table, the world counts it as
    left) cannot be seen: the run stops there instead of grasping at empty table ten times."""
    cell_path = ROOT / "config/cells/ssg_iiwa_declutter.yaml"
    ws = load_cell(cell_path).workspace
    cx, cy = ws.centre_xy_m
    case = tmp_path / "beyond.txt"
    write_test_case(
        case,
        [
            PlacedEntry("apple", (0.9, 0.1, 0.1), (cx, cy + ws.size_m / 2 + 0.045, 0.04), (0.0, 0.0, 0.0)),
            PlacedEntry(
                "tennis_ball", (0.8, 0.9, 0.1), (cx, cy - ws.size_m / 2 - 0.045, 0.04), (0.0, 0.0, 0.0)
            ),
        ],
    )
    evaluate._init_worker(
        str(cell_path),
        str(ROOT / "config/objects/table_5_1.yaml"),
        str(ROOT / "models/declutter/ssg_grasp_only/model.pt"),
        0,
    )
    try:
        session = evaluate._SESSION["session"]
        rec = evaluate.run_case(str(case), 0, 10, 3, seed=1)
        assert session.objects_left == 2 and session.observe().looks_clear()
        assert rec.actions == 0 and rec.metrics()["completion"] == 0.0
    finally:
        evaluate._SESSION.pop("session").close()
        evaluate._SESSION.clear()


def test_every_shipped_policy_names_files_found_from_any_checkout() -> None:
    """A shipped model's config names its cell and objects inside the package (relative), so
    ``declutter eval`` and ``play`` find them on a checkout at any path."""
    from scoopcell.app.config.kinds import find_config
    from scoopcell.app.declutter.policy import load_model

    models = sorted((ROOT / "models/declutter").glob("*/model.pt"))
    assert len(models) == 4
    for m in models:
        _, cfg = load_model(m)
        for key in ("cell", "objects"):
            assert not Path(cfg[key]).is_absolute(), (m, cfg[key])
            assert find_config(Path(cfg[key])).is_file(), (m, cfg[key])
