"""``scoopcell serve`` as a subprocess on a loopback endpoint, the simulated cell in another
(``scoopcell sim``), driven from a separate zenoh session as a supervisor would — and by
``scoopcell ctl``; and crash-resume: the controller killed with SIGKILL mid-pick, twice, and
the order completed with every item placed exactly once (``run --resume``, then the service's
``start {"resume": ...}``)."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import time
from pathlib import Path

import pytest
import zenoh.ext

from scoopcell.app.runs.run_log import read_events
from scoopcell.devices.zenoh_client import ArmClient
from tests.conftest import run_cli
from tests.peers.zenoh_helpers import free_port
from tests.supervision import Supervisor, peer, scoopcell, stop, task_file, wait_for_text

THREE = [{"item": "meatball", "count": 1, "target": t} for t in ("plate", "bowl", "glass")]


def _serve(task: Path, port: int, sim_port: int, log: Path, *extra: str) -> subprocess.Popen[bytes]:
    """``scoopcell serve`` listening on ``port``, its devices at ``sim_port``."""
    return scoopcell(
        "serve",
        str(task),
        "--listen",
        f"tcp/127.0.0.1:{port}",
        "--connect",
        f"tcp/127.0.0.1:{sim_port}",
        *extra,
        log=log,
    )


def _still(arm: ArmClient, wall_s: float = 0.3) -> bool:
    time.sleep(0.2)
    q0 = arm.joint_state().q_rad
    time.sleep(wall_s)
    return float(abs(arm.joint_state().q_rad - q0).max()) < 1e-3


@pytest.mark.integration
def test_serve_driven_by_a_supervisor_over_zenoh(tmp_path: Path) -> None:
    task = task_file(tmp_path, {"bin_table": {"item": "meatball", "count": 3}}, THREE, retries=5)
    p_sim, p_srv = free_port(), free_port()
    sim = scoopcell("sim", str(task), "--listen", f"tcp/127.0.0.1:{p_sim}", log=tmp_path / "sim.log")
    srv = None
    try:
        wait_for_text(tmp_path / "sim.log", "serving arm")
        srv = _serve(task, p_srv, p_sim, tmp_path / "serve.log")
        wait_for_text(tmp_path / "serve.log", "commands on scoopcell/cell1/cmd/*")
        s_sup, s_lab = peer(None, [p_srv]), peer(None, [p_sim])
        sup = Supervisor(s_sup, "cell1", s_lab)
        arm = ArmClient(s_lab, "cell1", "arm")
        late = peer(None, [p_srv])  # a supervisor joining late
        sub = None
        try:
            sup.wait_for(lambda s: all(d["present"] for d in s["devices"].values()), 30, "devices")
            # A supervisor joining late gets the current state at once, from the cache.
            got: list[dict] = []
            sub = zenoh.ext.declare_advanced_subscriber(
                late,
                "scoopcell/cell1/state",
                lambda s: got.append(json.loads(s.payload.to_bytes())),
                history=zenoh.ext.HistoryConfig(detect_late_publishers=True),
            )
            deadline = time.monotonic() + 3.0
            while not got and time.monotonic() < deadline:
                time.sleep(0.01)
            assert got and got[-1]["state"] == "idle" and got[-1]["cell_id"] == "cell1"

            # ctl, as an operator would, from a terminal.
            r = run_cli("ctl", "status", "--connect", f"tcp/127.0.0.1:{p_srv}", timeout_s=60)
            assert r.returncode == 0 and "cell cell1: idle" in r.stdout, r.stdout + r.stderr
            r = run_cli("ctl", "pause", "--connect", f"tcp/127.0.0.1:{p_srv}", timeout_s=60)
            assert r.returncode == 1 and "refused: cannot pause while idle" in r.stdout

            # Start, pause at the next safe point, resume; the late subscriber follows along.
            assert sup.cmd("start", {"order": THREE})["ok"]
            assert sup.cmd("pause")["ok"]
            assert not sup.cmd("start", {"order": THREE})["ok"]  # already running
            st = sup.wait_state("paused", 60)
            assert _still(arm)
            assert sup.cmd("resume")["ok"]
            sup.wait_for(lambda s: any(line["placed"] for line in s["order"]), 120, "a first item placed")
            # Abort: the arm stops, the order ends.
            assert sup.cmd("abort")["ok"]
            sup.wait_state("idle", 60)
            assert _still(arm)
            st = sup.wait_for(lambda s: s["last_summary"] is not None, 30, "the aborted order's summary")
            assert not st["last_summary"]["success"] and st["last_summary"]["final_state"] == "idle"
            assert any(s["state"] == "paused" for s in got) and any(s["state"] == "aborting" for s in got)
            # Estop is taken in any state: mid-order it stops the arm at once.
            assert sup.cmd("start", {"order": [{"item": "meatball", "count": 1, "target": "glass"}]})["ok"]
            sup.wait_for(
                lambda s: s["state"].startswith("running_") and s["state"] != "running_home", 60, "running"
            )
            assert sup.cmd("estop")["ok"]
            assert sup.wait_state("estopped", 10)
            assert _still(arm)
            assert not sup.cmd("start", {"order": THREE})["ok"]
            assert sup.cmd("estop")["ok"]  # accepted again, changes nothing
            assert sup.cmd("reset")["ok"]
            sup.wait_state("idle", 30)
            kinds = {e["kind"] for e in sup.events}
            assert {"transition", "placed", "run_started", "run_finished"} <= kinds
        finally:
            if sub is not None:
                sub.undeclare()
            late.close()
            sup.close()
            arm.disconnect()
            s_sup.close()
            s_lab.close()
    finally:
        if srv is not None:
            stop(srv)
        stop(sim)


def _run_dir(runs: Path, timeout_s: float = 60.0) -> Path:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        found = [d for d in runs.glob("run-*") if (d / "events.jsonl").exists()] if runs.exists() else []
        if found:
            return found[0]
        time.sleep(0.01)
    raise AssertionError(f"no run folder in {runs}")


def _kill_in(
    proc: subprocess.Popen[bytes], events: Path, state: str, placed_before: int, timeout_s: float = 120.0
) -> None:
    """SIGKILL ``proc`` once its log shows it entering ``state``, after ``placed_before`` placements."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        evs = read_events(events) if events.exists() else []
        placed = sum(1 for e in evs if e["kind"] == "placed")
        if placed >= placed_before and evs and evs[-1].get("state") == state:
            os.kill(proc.pid, signal.SIGKILL)
            proc.wait(10)
            return
        assert proc.poll() is None, "the controller ended before it could be killed"
        time.sleep(0.002)
    raise AssertionError(f"never saw the controller in {state}")


@pytest.mark.integration
def test_controller_killed_mid_pick_resumes_and_places_each_item_once(tmp_path: Path) -> None:
    task = task_file(tmp_path, {"bin_table": {"item": "meatball", "count": 3}}, THREE, retries=5)
    runs = tmp_path / "runs"
    p_sim, p_srv = free_port(), free_port()
    sim = scoopcell("sim", str(task), "--listen", f"tcp/127.0.0.1:{p_sim}", log=tmp_path / "sim.log")
    procs: list[subprocess.Popen[bytes]] = [sim]
    try:
        wait_for_text(tmp_path / "sim.log", "serving arm")
        # 1. scoopcell run, killed while picking the first item.
        run = scoopcell(
            "run",
            str(task),
            "--connect",
            f"tcp/127.0.0.1:{p_sim}",
            "--runs-dir",
            str(runs),
            log=tmp_path / "run1.log",
        )
        procs.append(run)
        folder = _run_dir(runs)
        _kill_in(run, folder / "events.jsonl", "running_pick", 0)
        with (folder / "events.jsonl").open("a") as f:
            f.write('{"seq": 999, "kind": "torn')  # as if the crash had cut a line in half
        # 2. scoopcell run --resume, killed while carrying the second item.
        again = scoopcell("run", "--resume", str(folder), log=tmp_path / "run2.log")
        procs.append(again)
        _kill_in(again, folder / "events.jsonl", "running_transfer", 1)
        # 3. The service resumes what is left.
        srv = _serve(task, p_srv, p_sim, tmp_path / "serve.log", "--runs-dir", str(runs))
        procs.append(srv)
        wait_for_text(tmp_path / "serve.log", "commands on scoopcell/cell1/cmd/*")
        s_sup, s_lab = peer(None, [p_srv]), peer(None, [p_sim])
        sup = Supervisor(s_sup, "cell1", s_lab)
        try:
            sup.wait_for(lambda s: all(d["present"] for d in s["devices"].values()), 30, "devices")
            r = sup.cmd("start", {"resume": str(folder)})
            assert r["ok"], r
            st = sup.wait_for(lambda s: s["last_summary"] is not None, 180, "the order's end")
            assert st["last_summary"]["success"], (st, (tmp_path / "serve.log").read_text()[-3000:])
            where = [i["where"] for i in sup.sim_items()]
        finally:
            sup.close()
            s_sup.close()
            s_lab.close()
        assert sorted(where) == ["bowl", "glass", "plate"]  # physics: each item placed once
        events = read_events(folder / "events.jsonl")
        placed = [e["line"] for e in events if e["kind"] == "placed"]
        assert sorted(placed) == [0, 1, 2]  # the log: each line placed exactly once
        assert [e["kind"] for e in events].count("run_resumed") == 2
        # The item in the scoops at the second crash went back to its source and was found again.
        recovered = [e for e in events if e["kind"] == "recovered"]
        assert [e["interrupted"] for e in recovered] == ["pick", "transfer"]
        assert recovered[1]["held"] and any(e["kind"] == "returned_to_source" for e in events)
        assert events[-1]["kind"] == "run_finished" and events[-1]["success"]
        seqs = [e["seq"] for e in events]
        assert seqs == sorted(seqs) and len(set(seqs)) == len(seqs)  # one numbering over three controllers
        assert "DONE" not in (tmp_path / "run2.log").read_text()
    finally:
        for p in reversed(procs):
            stop(p)
