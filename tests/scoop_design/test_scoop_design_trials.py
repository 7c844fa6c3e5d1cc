"""``kind: scoop_design`` trials: the ch. 3 wall grasp with designed scoops mounted — every
scoop at the same placements (the CNN's labels, each scene's grid saved), then the CNN's
choice against the original (Experiment 2's layout)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml

from scoopcell.app.cli.main import main

CONFIG = Path(__file__).resolve().parents[2] / "config"


def _scoops_file(tmp_path: Path) -> Path:
    scoops = {
        "original": {
            "scoop": "OS",
            "dx_mm": 50.0,
            "dy_mm": 0.0,
            "l_mm": 101.0,
            "w_mm": 70.0,
            "gamma_s_deg": 0.0,
        },
        "scoops": [
            {
                "scoop": "1A",
                "dx_mm": 72.0,
                "dy_mm": 0.0,
                "l_mm": 70.0,
                "w_mm": 60.0,
                "gamma_s_deg": 0.0,
                "weight": 1.0,
            }
        ],
    }
    path = tmp_path / "scoops.json"
    path.write_text(json.dumps(scoops))
    return path


def _trials_file(tmp_path: Path, name: str, **fields: object) -> Path:
    cfg = {
        "kind": "scoop_design",
        "cell": str(CONFIG / "cells" / "ssg_iiwa.yaml"),
        "objects_file": str(CONFIG / "objects" / "scoop_design_test.yaml"),
        "objects": ["orange"],
        "scoops_file": str(_scoops_file(tmp_path)),
        "trials_per_condition": 1,
        "seed": 11,
        "voxels_dir": str(tmp_path / "voxels" / name),
        **fields,
    }
    path = tmp_path / f"{name}.yaml"
    path.write_text(yaml.safe_dump(cfg))
    return path


def test_every_scoop_then_the_cnns_choice(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    labels = tmp_path / "labels"
    every = _trials_file(tmp_path, "labels")
    assert main(["trials", str(every), "--workers", "2", "--out", str(labels), "--json", "--quiet"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["scoops"] == ["OS", "1A"]
    assert summary["OS"]["trials"] == 1 and summary["1A"]["trials"] == 1
    trials = json.loads((labels / "results.json").read_text())["trials"]
    assert {t["scoop"] for t in trials} == {"OS", "1A"} and not any(t["error"] for t in trials)
    assert all(Path(t["voxels_path"]).exists() for t in trials)
    model = tmp_path / "select"
    assert (
        main(
            [
                "design",
                "train-select",
                "--labels",
                str(labels),
                "--out",
                str(model),
                "--epochs",
                "2",
                "--json",
            ]
        )
        == 0
    )
    assert json.loads(capsys.readouterr().out)["samples"] == 2
    objects = str(CONFIG / "objects" / "scoop_design_test.yaml")
    select = ["design", "select", "--object", "orange", "--objects", objects, "--model", str(model), "--json"]
    assert main(select) == 0
    picked = json.loads(capsys.readouterr().out)
    assert set(picked["predicted"]) == {"OS", "1A"} and picked["choice"] in ("OS", "1A")
    assert set(picked["plannable"]) == {"OS", "1A"}
    best_plannable = [s for s in ("OS", "1A") if picked["plannable"][s]]
    assert picked["choice"] == max(best_plannable or ["OS", "1A"], key=lambda s: picked["predicted"][s])
    assert all(0.0 <= p <= 1.0 for p in picked["predicted"].values())
    cnn = _trials_file(tmp_path, "exp2", selection="cnn", model_dir=str(model))
    assert (
        main(["trials", str(cnn), "--workers", "2", "--out", str(tmp_path / "exp2"), "--json", "--quiet"])
        == 0
    )
    exp2 = json.loads(capsys.readouterr().out)
    assert exp2["original"]["trials"] == 1 and exp2["optimal"]["trials"] == 1
    assert exp2["chosen"]["orange"][0] in ("OS", "1A")
    trials = json.loads((tmp_path / "exp2" / "results.json").read_text())["trials"]
    chosen = next(t for t in trials if t["condition"] == "optimal")
    assert set(json.loads(chosen["predicted"])) == {"OS", "1A"}
    assert set(json.loads(chosen["plannable"])) == {"OS", "1A"}
    assert "Thesis, Experiment 2" in (tmp_path / "exp2" / "results.md").read_text()


def test_scoop_design_trials_refuse_a_missing_design(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad = _trials_file(tmp_path, "bad", scoops_file=str(tmp_path / "none.json"))
    assert main(["trials", str(bad), "--quiet"]) == 2
    assert "run scoopcell design scoops first" in capsys.readouterr().err
    no_model = _trials_file(tmp_path, "nomodel", selection="cnn", model_dir=str(tmp_path / "none"))
    assert main(["trials", str(no_model), "--quiet"]) == 2
    assert "no trained selection CNN" in capsys.readouterr().err


def test_the_choice_skips_a_scoop_the_planner_finds_no_pose_with() -> None:
    """The brown box (100 x 145 x 65 mm) with its 100 mm side across the wall stands out
    farther than the original scoop's fingers (85 mm off the plate): the scoop grasp's planner
    finds no pose with it, and does with a plate 30 mm farther from them. The CNN ranks by
    learnt rates; the choice skips the scoop the planner cannot use."""
    from scoopcell.app.cli.scoop_design_trials import ORIGINAL, capture_scene_grid
    from scoopcell.app.scoop_design.selection import choose_scoop
    from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
    from scoopcell.app.scoop_grasp.trials import SsgTrialSpec
    from scoopcell.planners.grippers.scoop_part import ORIGINAL_SSG_SCOOP, ScoopParams

    cell_path = CONFIG / "cells" / "ssg_iiwa.yaml"
    spec = SsgTrialSpec(
        0,
        "brown_box",
        "select",
        "against_wall",
        "wall",
        "f_o2",
        5,
        load_ssg_cell(cell_path).object_area_xy_m,
        0.0,
        str(cell_path),
        0.5,
        str(CONFIG / "objects" / "scoop_design_test.yaml"),
        scoop=ORIGINAL,
        voxels_path=None,
    )
    wide = ScoopParams(ORIGINAL_SSG_SCOOP.dx_m + 0.03, 0.0, 0.101, 0.07, 0.0)
    plannable = capture_scene_grid(spec, {"OS": ORIGINAL_SSG_SCOOP, "wide": wide})
    assert plannable == {"OS": False, "wide": True}
    assert choose_scoop({"OS": 0.9, "wide": 0.2}, plannable) == "wide"
    assert choose_scoop({"OS": 0.9, "wide": 0.2}, {"OS": False, "wide": False}) == "OS"  # none: the CNN's
