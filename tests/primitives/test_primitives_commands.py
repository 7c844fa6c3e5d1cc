"""The primitives system from its commands, small: synthetic demonstrations on the bench, the
models fitted from them, grasps of a novel object with the learned primitives (Table 4.4's
campaign), and the primitives grasp under the cell machine."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from scoopcell.app.cli.main import main
from scoopcell.app.primitives.dataset import read_dataset
from scoopcell.app.primitives.fit import load_models
from tests.conftest import ROOT


def test_demonstrations_are_kept_only_when_held(fitted: Path) -> None:
    info = json.loads((fitted / "ds" / "meta" / "info.json").read_text())
    eps = read_dataset(fitted / "ds")
    assert info["attempts"] == 27 and 6 <= len(eps) <= 27 and all(e.held for e in eps)
    for e in eps:  # the recorded pre-grasp is the frame where the fingers began to close
        assert e.state[e.pregrasp_frame, 9] < 0.2 < e.state[-1, 9]  # flexion: open there, closed at the end
        assert len(e.cloud_world_m) > 40


def test_fitted_models_carry_the_dataset_hash_and_primitives(fitted: Path) -> None:
    record = json.loads((fitted / "models" / "models.json").read_text())
    assert len(record["dataset_sha256"]) == 64
    models = load_models(fitted / "models")
    prims = [p for ps in models["bbox"].primitives.values() for p in ps]
    assert prims and "B" in models["bbox"].trajectories
    assert (fitted / "models" / "fig_4_5.png").stat().st_size > 1000


def test_table_4_4_campaign_on_a_novel_object(fitted: Path, capsys: pytest.CaptureFixture[str]) -> None:
    trials = fitted / "t44.yaml"
    trials.write_text(
        "kind: primitives\n"
        f"cell: {ROOT / 'config/cells/ssg_ur5_primitives.yaml'}\n"
        f"objects_file: {ROOT / 'config/objects/primitives_test.yaml'}\n"
        f"models: {fitted / 'models'}\napproaches: [bbox]\ntrials_per_condition: 2\nseed: 3\n"
    )
    capsys.readouterr()
    code = main(
        ["trials", str(trials), "--object", "plum", "--out", str(fitted / "t44"), "--workers", "2", "--json"]
    )
    assert code in (0, 1)
    summary = json.loads(capsys.readouterr().out.strip().splitlines()[-1])
    assert summary["bbox"]["trials"] >= 2 and set(summary["bbox"]["by_strategy"]) <= {"A", "B", "C"}
    assert summary["per_object"]["plum"]["bbox"]["class"] is not None
    assert "| plum |" in (fitted / "t44" / "results.md").read_text()
    assert np.isfinite(summary["choose_ms_median"])


def test_trials_refuse_missing_models(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    trials = tmp_path / "t.yaml"
    trials.write_text(
        "kind: primitives\n"
        f"cell: {ROOT / 'config/cells/ssg_ur5_primitives.yaml'}\n"
        f"objects_file: {ROOT / 'config/objects/primitives_test.yaml'}\n"
        f"models: {tmp_path / 'nothing'}\n"
    )
    assert main(["trials", str(trials), "--json"]) == 2
    assert "field models" in capsys.readouterr().err
