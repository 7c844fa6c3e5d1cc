"""The cell machine's rules: safe-point pause, estop and abort from anywhere, clear refusals."""

from __future__ import annotations

import pytest

from scoopcell.behaviors.cell_machine import CellController, cell_machine
from scoopcell.behaviors.tray.machine import TRAY_MACHINE

CELL_MACHINE = cell_machine(TRAY_MACHINE)


@pytest.fixture()
def cell():
    stops: list[str] = []
    events: list[dict] = []
    c = CellController(
        stop_arm=lambda: stops.append("stop"), task_machine=TRAY_MACHINE, on_event=events.append
    )
    return c, stops, events


def test_a_run_from_start_to_done(cell) -> None:
    c, stops, events = cell
    assert c.command("start").ok and c.state == "homing"
    c.homed()
    assert c.state == "running_home"  # the task's machine, nested in running
    c.succeeded()
    assert c.state == "running_approach" and c.task_state == "approach"
    c.finished()
    assert c.state == "done" and not stops
    assert [e["state"] for e in events] == ["homing", "running_home", "running_approach", "done"]
    assert c.command("reset").state == "idle"


def test_pause_waits_for_a_safe_point(cell) -> None:
    c, _, _ = cell
    c.command("start")
    c.homed()
    for outcome in ("succeeded", "succeeded", "succeeded", "succeeded"):
        c.trigger(outcome)
    assert c.state == "running_pick"
    assert c.command("pause").ok and c.state == "running_pick"  # e.g. a scoop half under an item
    assert c.pause_requested and c.command("pause").ok is False  # already requested
    assert c.command("resume").ok is False  # not paused yet
    c.succeeded()  # pick → lift: the executor only calls safe_point in safe states
    c.succeeded()
    c.succeeded()
    c.succeeded()  # placed: running_next
    c.safe_point()
    assert c.state == "paused" and not c.pause_requested
    assert c.command("resume").state == "running_home"  # re-homes and re-scans


@pytest.mark.parametrize("where", ["idle", "homing", "running_pick", "paused", "fault", "done"])
def test_estop_from_every_state_stops_the_arm(cell, where: str) -> None:
    c, stops, _ = cell
    c.machine.set_state(where)
    r = c.command("estop")
    assert r.ok and c.state == "estopped" and stops == ["stop"]


def test_abort_stops_the_arm_and_returns_to_idle(cell) -> None:
    c, stops, _ = cell
    c.command("start")
    c.homed()
    assert c.command("abort").state == "aborting" and stops == ["stop"]
    c.stopped()
    assert c.state == "idle"


def test_out_of_state_and_unknown_commands_change_nothing(cell) -> None:
    c, stops, events = cell
    for verb, why in [("resume", "cannot resume while idle"), ("pause", "cannot pause while idle"),
                      ("abort", "cannot abort while idle"), ("reset", "cannot reset while idle"),
                      ("fly", "unknown command 'fly'")]:  # fmt: skip
        r = c.command(verb)
        assert r.ok is False and why in (r.error or "") and r.state == "idle"
    c.command("start")
    r = c.command("start")
    assert r.ok is False and r.error == "cannot start while homing"
    assert c.state == "homing" and not stops and [e["state"] for e in events] == ["homing"]


def test_the_rulebook_is_data() -> None:
    triggers = {t["trigger"] for t in CELL_MACHINE["transitions"]}
    assert {"start", "pause", "resume", "abort", "estop", "fault", "reset"} <= triggers
    estop = next(t for t in CELL_MACHINE["transitions"] if t["trigger"] == "estop")
    assert estop["source"] == "*"


def test_diagram_command_writes_mermaid(tmp_path) -> None:
    import subprocess
    import sys

    from tests.conftest import ROOT

    out = tmp_path / "cell.md"
    r = subprocess.run(
        [sys.executable, "-m", "scoopcell.app.cli", "diagram", "cell", "--markdown", "--out", str(out)],
        cwd=ROOT, capture_output=True, text=True, timeout=60,
    )  # fmt: skip
    assert r.returncode == 0, r.stderr
    text = out.read_text()
    assert text.startswith("```mermaid") and "stateDiagram-v2" in text
    for state in CELL_MACHINE["states"]:
        assert f'state "{state if isinstance(state, str) else state["name"]}"' in text
    assert "running --> paused: safe_point" in text
    assert "running_pick --> running_lift: succeeded" in text  # the nested tray machine
