"""The scoop grasp under the one cell controller: ``scoopcell serve config/tasks/ssg_grasp.yaml``
as a process on loopback, the simulated SSG bench in another (``scoopcell sim``), driven by
``scoopcell ctl`` and a supervisor's zenoh session through start, pause, resume, abort, estop,
reset, and a fault (the bench's process dies) with resume after it is back. Malformed and
out-of-state commands are refused with the reason and change nothing."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from pathlib import Path

import pytest

from scoopcell.devices.zenoh_client import ArmClient
from tests.conftest import ROOT
from tests.peers.zenoh_helpers import free_port
from tests.supervision import Supervisor, peer, scoopcell, stop, wait_for_text

CELL_ID = "ssgt"
BOWL = {"order": [{"object": "metal_bowl", "plane": "table"}]}


def _bench(port: int, log: Path) -> subprocess.Popen[bytes]:
    proc = scoopcell(
        "sim",
        "config/cells/ssg_iiwa.yaml",
        "--object",
        "metal_bowl",
        "--cell-id",
        CELL_ID,
        "--seed",
        "5",
        "--listen",
        f"tcp/127.0.0.1:{port}",
        log=log,
    )
    wait_for_text(log, "serving arm, hand, camera, ft")
    return proc


def _ctl(port: int, *args: str) -> subprocess.CompletedProcess[str]:
    """``scoopcell ctl ARGS`` against the service at ``port``, as an operator types it."""
    return subprocess.run(
        [
            sys.executable,
            "-m",
            "scoopcell.app.cli",
            "ctl",
            *args,
            "--cell-id",
            CELL_ID,
            "--connect",
            f"tcp/127.0.0.1:{port}",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
    )


def _still(arm: ArmClient, wall_s: float = 0.3) -> bool:
    time.sleep(0.2)
    q0 = arm.joint_state().q_rad
    time.sleep(wall_s)
    return float(abs(arm.joint_state().q_rad - q0).max()) < 1e-3


def _refused_and_unchanged(sup: Supervisor, verb: str, body: object, why: str) -> None:
    before = sup.state()["state"]
    r = sup.cmd(verb, raw=body) if isinstance(body, bytes) else sup.cmd(verb, body)
    assert not r["ok"] and why in r["error"], r
    assert r["state"]["state"] == before


@pytest.mark.integration
def test_the_scoop_grasp_served_and_commanded_like_the_tray(tmp_path: Path) -> None:
    p_sim, p_srv = free_port(), free_port()
    bench = _bench(p_sim, tmp_path / "sim.log")
    srv = scoopcell(
        "serve",
        "config/tasks/ssg_grasp.yaml",
        "--cell-id",
        CELL_ID,
        "--runs-dir",
        str(tmp_path / "runs"),
        "--listen",
        f"tcp/127.0.0.1:{p_srv}",
        "--connect",
        f"tcp/127.0.0.1:{p_sim}",
        log=tmp_path / "serve.log",
    )
    try:
        wait_for_text(tmp_path / "serve.log", f"commands on scoopcell/{CELL_ID}/cmd/*")
        s_sup, s_lab = peer(None, [p_srv]), peer(None, [p_sim])
        sup = Supervisor(s_sup, CELL_ID, s_lab)
        arm = ArmClient(s_lab, CELL_ID, "arm")
        try:
            sup.wait_for(lambda s: all(d["present"] for d in s["devices"].values()), 30, "devices")
            r = _ctl(p_srv, "status")
            assert r.returncode == 0 and f"cell {CELL_ID}: idle" in r.stdout, r.stdout + r.stderr
            r = _ctl(p_srv, "pause")
            assert r.returncode == 1 and "refused: cannot pause while idle" in r.stdout

            # Malformed orders and payloads: refused with the reason, nothing changes.
            _refused_and_unchanged(sup, "start", {"order": []}, "bad order: order")
            _refused_and_unchanged(sup, "start", {"order": [{"object": "bowl", "plane": "ceiling"}]}, "plane")
            _refused_and_unchanged(sup, "start", {"orders": BOWL["order"]}, "start takes no field orders")
            _refused_and_unchanged(sup, "start", b"\xff{not json", "payload is not JSON")
            _refused_and_unchanged(sup, "resume", None, "cannot resume while idle")

            # Start, pause at a safe point (perceive or plan), resume, then abort: the arm stops.
            # (start and pause from the supervisor's session: the simulated bench runs faster than
            # the clock, and its safe points, perceive and plan, pass within a second)
            assert sup.cmd("start", BOWL)["ok"]
            assert sup.cmd("pause")["ok"]
            r = sup.cmd("start", BOWL)  # the cell moves on while it is refused: its state is not compared
            assert not r["ok"] and "cannot start while" in r["error"], r
            sup.wait_state("paused", 60)
            assert _still(arm)
            assert _ctl(p_srv, "resume").returncode == 0
            sup.wait_for(
                lambda s: s["task_state"] in ("orient", "approach", "slide", "flex"), 90, "the grasp"
            )
            assert _ctl(p_srv, "abort").returncode == 0
            st = sup.wait_for(lambda s: s["last_summary"] is not None and s["state"] == "idle", 60, "aborted")
            assert st["last_summary"]["run_id"] == st["run_id"]
            assert not st["last_summary"]["success"] and st["last_summary"]["final_state"] == "idle"
            assert _still(arm)
            # The aborted grasp may leave the bowl anywhere (tipped, half lifted): a fresh bench
            # for the next order, so that it starts from the same scene whatever the machine's load.
            arm.disconnect()
            stop(bench)
            bench = _bench(p_sim, tmp_path / "sim1.log")
            sup.wait_for(lambda s: all(d["present"] for d in s["devices"].values()), 30, "devices back")
            arm = ArmClient(s_lab, CELL_ID, "arm")

            # Estop mid-grasp stops the arm at once; only reset leaves it.
            assert sup.cmd("start", BOWL)["ok"]
            sup.wait_for(lambda s: s["task_state"] in ("plan", "set_fingers", "orient"), 90, "planning")
            assert _ctl(p_srv, "estop").returncode == 0
            sup.wait_state("estopped", 10)
            assert _still(arm)
            _refused_and_unchanged(sup, "start", BOWL, "cannot start while estopped")
            estopped_run = sup.state()["run_id"]
            assert _ctl(p_srv, "reset").returncode == 0
            sup.wait_for(
                lambda s: s["state"] == "idle" and (s["last_summary"] or {}).get("run_id") == estopped_run,
                30,
                "the estopped order's end",
            )
            arm.disconnect()

            # A fault: the bench's process dies mid-order. The cell faults; resume is refused
            # while the devices are gone; with the bench back, resume recovers and the bowl
            # is grasped and carried to the drop-off.
            r = sup.cmd("start", BOWL)
            assert r["ok"], r["error"]
            run_id = r["run_id"]
            sup.wait_for(lambda s: s["task_state"] in ("plan", "set_fingers", "orient"), 90, "planning")
            stop(bench)
            st = sup.wait_state("fault", 30)
            assert "not present" in (st["fault"] or ""), st
            r = sup.cmd("resume")
            assert not r["ok"] and "cannot resume" in r["error"]
            bench = _bench(p_sim, tmp_path / "sim2.log")
            sup.wait_for(lambda s: all(d["present"] for d in s["devices"].values()), 30, "devices back")
            assert _ctl(p_srv, "resume").returncode == 0
            st = sup.wait_for(  # the summary comes just after the cell reaches done
                lambda s: s["state"] == "done" and (s["last_summary"] or {}).get("run_id") == run_id,
                180,
                "done",
            )
            assert st["last_summary"]["success"], (st["order"], st["last_summary"])
            assert [line["outcome"] for line in st["order"]] == ["done"]
            kinds = [e["kind"] for e in sup.events]
            assert {"run_started", "recovered", "grasp_line_finished", "run_finished"} <= set(kinds)
            # ctl start from the order file: the bowl is in the drop-off now, so the line fails
            # in perceive and the order still ends done, as ctl status says.
            r = _ctl(p_srv, "start", "config/orders/ssg_bowl.yaml")
            assert r.returncode == 0 and "ok: start (run run-" in r.stdout, r.stdout + r.stderr
            last = r.stdout.split("(run ")[1].split(")")[0]
            sup.wait_for(lambda s: (s["last_summary"] or {}).get("run_id") == last, 120, "the last order")
            r = _ctl(p_srv, "status")
            assert "metal_bowl on the table: failed in perceive" in r.stdout, r.stdout
            runs = sorted((tmp_path / "runs").glob("run-*"))
            assert len(runs) == 4
            summary = json.loads((runs[-2] / "summary.json").read_text())
            assert summary["success"] and summary["lines"][0]["outcome"] == "done"
        finally:
            sup.close()
            arm.disconnect()
            s_sup.close()
            s_lab.close()
    finally:
        stop(srv)
        stop(bench)
