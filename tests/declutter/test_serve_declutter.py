"""Decluttering under the one cell controller: ``scoopcell serve`` of a ``kind: declutter``
task as a process, the simulated cell (SSG, a two-object test case) in another, an order
started by a supervisor on zenoh, paused between actions, resumed and watched to its
summary; malformed orders refused, nothing changed."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from scoopcell.app.declutter.policy import save_model
from scoopcell.planners.declutter.q_network import DeclutterQNet
from tests.conftest import ROOT
from tests.peers.zenoh_helpers import free_port
from tests.supervision import Supervisor, peer, start_sim_and_service, stop

CELL_ID = "declt"


@pytest.mark.integration
def test_decluttering_served_paused_and_commanded(tmp_path: Path) -> None:
    p_sim, p_srv = free_port(), free_port()
    policy = tmp_path / "model.pt"
    save_model(policy, DeclutterQNet(("grasp",)), {"primitives": ["grasp"], "width": 32})
    case = tmp_path / "case.txt"
    case.write_text(
        "apple 0.8 0.1 0.1 0.55 0.0 0.0375 0 0 0\ntennis_ball 0.8 0.9 0.2 0.62 0.08 0.0325 0 0 0\n"
    )
    task = tmp_path / "task.yaml"
    task.write_text(
        f"kind: declutter\ncell: {ROOT / 'config/cells/ssg_iiwa_declutter.yaml'}\npolicy: {policy}\ntime_limit_s: 600\n"
    )
    procs = start_sim_and_service(
        tmp_path,
        task,
        p_sim,
        p_srv,
        sim_args=("--case", str(case)),
        serve_args=("--runs-dir", str(tmp_path / "runs")),
        sim_target=ROOT / "config/cells/ssg_iiwa_declutter.yaml",
        cell_id=CELL_ID,
    )
    try:
        s_sup, s_lab = peer(None, [p_srv]), peer(None, [p_sim])
        sup = Supervisor(s_sup, CELL_ID, s_lab)
        try:
            sup.wait_for(lambda s: all(d["present"] for d in s["devices"].values()), 30, "devices")
            for body, why in (
                ({"order": {"max_actions": 0}}, "max_actions"),
                ({"order": {"max_actions": "lots"}}, "max_actions"),
                ({"orders": {}}, "start takes no field orders"),
            ):
                r = sup.cmd("start", body)
                assert not r["ok"] and why in r["error"], r
                assert r["state"]["state"] == "idle"
            assert sup.cmd("start", {"order": {"max_actions": 3, "max_failures_in_row": 3}})["ok"]
            assert sup.cmd("pause")["ok"]
            sup.wait_state("paused", 120)
            assert not sup.cmd("start", {"order": {}})["ok"]  # one order at a time
            assert sup.cmd("resume")["ok"]
            st = sup.wait_for(
                lambda s: s["last_summary"] is not None and s["state"] in ("idle", "done"), 300, "the order"
            )
            summary = st["last_summary"]
            events = [
                json.loads(x)
                for x in (tmp_path / "runs" / summary["run_id"] / "events.jsonl").read_text().splitlines()
            ]
            states = [e["state"] for e in events if e["kind"] == "declutter_state"]
            # a pause that lands while the first perceive runs preempts it, and the resume
            # perceives again: then a decision, whichever way the pause fell
            first = states.index("decide")
            assert first >= 1 and set(states[:first]) == {"perceive"}, states
            # the pause took effect between actions (the hand home and empty), not inside one
            moves = [e["state"] for e in events if e["kind"] == "transition"]
            k = moves.index("paused")
            assert moves[k - 1] in ("running_perceive", "running_decide"), moves
            assert 1 <= states.count("act") <= 3  # the order's max_actions
            assert summary["final_state"] == "done", summary
        finally:
            sup.close()
            s_sup.close()
            s_lab.close()
    finally:
        for p in reversed(procs):
            stop(p)
