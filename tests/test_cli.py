"""The command line as a user meets it: a file's system chosen by its one ``kind:`` field,
bad numbers refused before anything runs, each campaign in its own folder, and exit code 1
when a trial crashed."""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import pytest

from scoopcell.app.campaigns.engine import Campaign, crashed
from scoopcell.app.cli.main import main
from scoopcell.app.config.kinds import read_kind
from scoopcell.app.config.loading import ConfigError
from tests.conftest import ROOT, run_cli


def test_every_shipped_task_trials_and_cell_file_names_a_known_system() -> None:
    for folder in ("tasks", "trials", "cells", "design", "primitives", "declutter"):
        for path in sorted((ROOT / "config" / folder).glob("*.yaml")):
            assert read_kind(path) in (
                "tray",
                "scoop_grasp",
                "topology",
                "scoop_design",
                "primitives",
                "declutter",
            ), path


def test_a_file_without_a_kind_or_with_an_unknown_one_is_refused_naming_the_field(tmp_path: Path) -> None:
    none = tmp_path / "none.yaml"
    none.write_text("cell: ../cells/dsg_ur5.yaml\n")
    with pytest.raises(ConfigError, match=r"none\.yaml: field kind: missing"):
        read_kind(none)
    odd = tmp_path / "odd.yaml"
    odd.write_text("kind: welding\n")
    with pytest.raises(ConfigError, match="unknown system 'welding'"):
        read_kind(odd)
    r = run_cli("trials", str(odd))
    assert r.returncode == 2 and "field kind" in r.stderr


@pytest.mark.parametrize("value", ["0", "-3", "two"])
def test_trials_per_condition_and_workers_must_be_at_least_one(value: str) -> None:
    for flag in ("--trials-per-condition", "--workers"):
        with pytest.raises(SystemExit) as e:
            main(["trials", "config/trials/competition.yaml", flag, value])
        assert e.value.code == 2


def test_the_version_is_printed(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit) as e:
        main(["--version"])
    assert e.value.code == 0 and capsys.readouterr().out.startswith("scoopcell ")


def _fake_campaign(kind: str, fail_index: int | None) -> Campaign:
    """A campaign whose trials run here: trial ``fail_index`` crashes (its error is recorded)."""

    def run_trial(spec: int) -> Any:
        return argparse.Namespace(index=spec, error="RuntimeError: boom" if spec == fail_index else None)

    def write(out: Path, summary: dict[str, Any], results: list[Any], cfg: Any) -> None:
        out.mkdir(parents=True, exist_ok=True)
        (out / "results.json").write_text(json.dumps(summary))
        (out / "results.md").write_text(f"{summary['n']} trials\n")

    return Campaign(
        kind=kind,
        load=lambda path, options: {"n": options.trials_per_condition or 3},
        plan=lambda cfg, path, k: list(range(cfg["n"])),
        run_trial=run_trial,
        successes=lambda r: int(r.error is None),
        summarise=lambda results, cfg: {"n": len(results), "crashed": len(crashed(results))},
        write_outputs=write,
        describe=lambda cfg, n: f"{n} fake trials",
    )


def test_each_campaign_writes_its_own_folder_and_a_crashed_trial_exits_1(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    for name, kind in (("competition", "tray"), ("ssg_exp1", "scoop_grasp")):
        (tmp_path / f"{name}.yaml").write_text(f"kind: {kind}\n")
    monkeypatch.setattr(
        "scoopcell.app.campaigns.registry.campaign_for", lambda kind: _fake_campaign(kind, None)
    )
    args = ["--workers", "1", "--quiet", "--json"]
    assert main(["trials", "competition.yaml", *args]) == 0
    assert main(["trials", "ssg_exp1.yaml", *args]) == 0
    assert (tmp_path / "runs/trials/competition/results.json").exists()
    assert (tmp_path / "runs/trials/ssg_exp1/results.json").exists()
    monkeypatch.setattr("scoopcell.app.campaigns.registry.campaign_for", lambda kind: _fake_campaign(kind, 1))
    assert main(["trials", "competition.yaml", *args, "--out", "crashed"]) == 1
    assert json.loads((tmp_path / "crashed/results.json").read_text())["crashed"] == 1


def test_help_texts_show_the_defaults_worth_showing(capsys) -> None:  # type: ignore[no-untyped-def]
    from scoopcell.app.cli.main import main

    with pytest.raises(SystemExit):
        main(["panel", "--help"])
    text = " ".join(capsys.readouterr().out.split())
    assert "(default: 127.0.0.1:8080)" in text and "(default: cell1)" in text
    assert "(default: None)" not in text and "(default: False)" not in text
