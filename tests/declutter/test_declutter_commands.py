"""The declutter commands as a user runs them: eval's JSON and files on a small test file,
play, make-case, and clear refusals of bad input (exit 2, naming what is wrong)."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from scoopcell.app.cli.main import main
from scoopcell.app.declutter.policy import save_model
from scoopcell.app.declutter.scenes import read_test_case
from scoopcell.planners.declutter.q_network import DeclutterQNet
from tests.conftest import ROOT


@pytest.fixture(scope="module")
def policy(tmp_path_factory: pytest.TempPathFactory) -> Path:
    out = tmp_path_factory.mktemp("declutter_policy") / "model.pt"
    cfg = {"primitives": ["push", "grasp"], "width": 32, "cell": "config/cells/ssg_iiwa_declutter.yaml"}
    save_model(out, DeclutterQNet(("push", "grasp")), cfg)
    return out


def test_make_case_then_eval_gives_table_5_2_metrics(
    policy: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    case = tmp_path / "case.txt"
    assert (
        main(["declutter", "make-case", "--names", "apple,tuna_fish_can", "--seed", "4", "--out", str(case)])
        == 0
    )
    entries = read_test_case(case)
    assert {e.name for e in entries} <= {"apple", "tuna_fish_can"} and entries
    cfg = tmp_path / "eval.yaml"
    cfg.write_text(
        f"kind: declutter\nobjects: {ROOT / 'config/objects/table_5_1.yaml'}\ntest_cases: [{case}]\n"
        "runs_per_scene: 2\nmax_failures_in_row: 2\nmax_actions_per_object: 1\nworkers: 2\n"
    )
    capsys.readouterr()
    assert (
        main(
            ["declutter", "eval", str(cfg), "--policy", str(policy), "--out", str(tmp_path / "ev"), "--json"]
        )
        == 0
    )
    res = json.loads(capsys.readouterr().out)
    assert set(res["all"]) >= {"completion", "action_efficiency", "grasp_success"}
    assert len(res["scenes"]) == 1 and res["scenes"][0]["runs"] == 2
    for v in (res["all"]["completion"], res["all"]["action_efficiency"], res["all"]["grasp_success"]):
        assert 0.0 <= v <= 1.0
    runs = [json.loads(x) for x in (tmp_path / "ev" / "runs.jsonl").read_text().splitlines()]
    assert len(runs) == 2 and all(1 <= r["actions"] <= len(entries) for r in runs)
    md = (tmp_path / "ev" / "results.md").read_text()
    assert "| all | 2 |" in md and "80.7" not in md  # a push-grasp policy is set beside the push-grasp row
    assert "73.4" in md


def test_play_runs_a_policy_on_a_case(policy: Path, capsys: pytest.CaptureFixture[str]) -> None:
    case = ROOT / "config/declutter/test_cases/test-03-train.txt"
    code = main(
        ["declutter", "play", "--policy", str(policy), "--case", str(case), "--max-actions", "2", "--json"]
    )
    lines = [x for x in capsys.readouterr().out.splitlines() if x.startswith("{")]
    assert code in (0, 1) and len(lines) == 2
    assert {"primitive", "rotation", "row", "col", "reward"} <= set(json.loads(lines[0]))


def test_bad_input_is_refused_with_the_reason(
    policy: Path, tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    bad_case = tmp_path / "bad.txt"
    bad_case.write_text("apple 1 0 0 0.5 0.0\n")
    assert main(["declutter", "play", "--policy", str(policy), "--case", str(bad_case)]) == 2
    assert "bad.txt:1: expected" in capsys.readouterr().err
    unknown = tmp_path / "unknown.txt"
    unknown.write_text("a_unicorn 1 0 0 0.5 0.0 0.02 0 0 0\n")
    assert main(["declutter", "play", "--policy", str(policy), "--case", str(unknown)]) == 2
    assert "unknown object 'a_unicorn'" in capsys.readouterr().err
    assert main(["declutter", "make-case", "--names", "apple,unicorn", "--out", str(tmp_path / "x.txt")]) == 2
    not_policy = tmp_path / "model.pt"
    not_policy.write_text("not a checkpoint")
    assert main(["declutter", "play", "--policy", str(not_policy), "--case", str(bad_case)]) == 2
    assert "not a declutter policy" in capsys.readouterr().err
    cfg = tmp_path / "train.yaml"
    cfg.write_text(
        "kind: declutter\ncell: x.yaml\nobjects: y.yaml\ntraining_objects: [apple]\nprimitives: [grasp, grab]\n"
    )
    assert main(["declutter", "train", str(cfg), "--out", str(tmp_path / "m")]) == 2
    assert "primitives" in capsys.readouterr().err
    ev = tmp_path / "eval.yaml"
    ev.write_text(
        f"kind: declutter\nobjects: {ROOT / 'config/objects/table_5_1.yaml'}\ntest_cases: [{bad_case}]\n"
    )
    assert main(["declutter", "eval", str(ev), "--policy", str(policy), "--out", str(tmp_path / "e")]) == 2
    assert main(["declutter", "eval", str(ev), "--policy", str(tmp_path / "missing.pt")]) == 2
