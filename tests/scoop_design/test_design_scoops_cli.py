"""``scoopcell design scoops``: pairs optimised in workers, each written when done (a rerun
resumes), clustered into scoops; bad input refused."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from scoopcell.app.cli.main import main


def test_design_scoops_writes_pairs_scoops_and_resumes(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    out = tmp_path / "scoops"
    argv = ["design", "scoops", "--hand", "softhand", "--object", "apple", "--object", "mug"]
    argv += ["--object", "cracker_box", "--walls", "2", "--workers", "2", "--out", str(out), "--json"]
    assert main(argv) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["hand"] == "softhand" and summary["pairs"] == 6
    assert 0.0 < summary["s_per_pair"] < 30.0
    assert summary["pairs_with_scoop_contact"] >= 3  # the apple and the mug reach the scoop
    assert summary["k"] >= 1 and len(summary["scoops"]) == summary["k"]
    for s in summary["scoops"]:
        assert 0.04 * 1e3 <= s["l_mm"] <= 0.12 * 1e3 and abs(s["gamma_s_deg"]) <= 30.0 + 1e-6
    pairs = sorted((out / "pairs").glob("*.json"))
    assert len(pairs) == 6
    assert "thesis | 2A" in (out / "table_6_1.md").read_text()
    # a rerun resumes: nothing is optimised again, the same scoops come out
    stamps = [p.stat().st_mtime_ns for p in pairs]
    (out / "pairs" / "0003.json").unlink()  # as if stopped before this pair
    assert main(argv) == 0
    again = json.loads(capsys.readouterr().out)
    assert [p.stat().st_mtime_ns for i, p in enumerate(sorted((out / "pairs").glob("*.json"))) if i != 3] == [
        s for i, s in enumerate(stamps) if i != 3
    ]
    assert again["scoops"] == summary["scoops"]


def test_design_scoops_refuses_bad_input(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    base = ["design", "scoops", "--hand", "ssg", "--out", str(tmp_path / "x")]
    assert main([*base, "--object", "no_such_thing"]) == 2
    assert "unknown object 'no_such_thing'" in capsys.readouterr().err
    assert main([*base, "--walls", "0"]) == 2
    with pytest.raises(SystemExit) as e:
        main(["design", "scoops", "--hand", "barrett"])
    assert e.value.code == 2
    assert not (tmp_path / "x").exists()
