"""The primitives grasp under the one cell controller: ``scoopcell serve`` of a ``kind:
primitives`` task as a process, the simulated UR5 bench in another, an order started by a
supervisor on zenoh and watched through to its summary; malformed orders refused, nothing
changed."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from tests.conftest import ROOT
from tests.peers.zenoh_helpers import free_port
from tests.supervision import Supervisor, peer, start_sim_and_service, stop

CELL_ID = "primt"


@pytest.mark.integration
def test_the_primitives_grasp_served_and_commanded(fitted: Path, tmp_path: Path) -> None:
    p_sim, p_srv = free_port(), free_port()
    task = tmp_path / "task.yaml"
    task.write_text(
        f"kind: primitives\ncell: {ROOT / 'config/cells/ssg_ur5_primitives.yaml'}\n"
        f"models: {fitted / 'models'}\napproach: bbox\nseed: 0\ntime_limit_s: 300\n"
    )
    procs = start_sim_and_service(
        tmp_path,
        task,
        p_sim,
        p_srv,
        sim_args=("--objects", "config/objects/primitives_train.yaml", "--object", "apple", "--seed", "5"),
        serve_args=("--runs-dir", str(tmp_path / "runs")),
        sim_target=ROOT / "config/cells/ssg_ur5_primitives.yaml",
        cell_id=CELL_ID,
    )
    try:
        s_sup, s_lab = peer(None, [p_srv]), peer(None, [p_sim])
        sup = Supervisor(s_sup, CELL_ID, s_lab)
        try:
            sup.wait_for(lambda s: all(d["present"] for d in s["devices"].values()), 30, "devices")
            for body, why in (
                ({"order": []}, "bad order: order"),
                ({"order": [{"object": "apple", "primitive": -1}]}, "primitive"),
                ({"orders": []}, "start takes no field orders"),
            ):
                r = sup.cmd("start", body)
                assert not r["ok"] and why in r["error"], r
                assert r["state"]["state"] == "idle"
            assert sup.cmd("start", {"order": [{"object": "apple"}]})["ok"]
            st = sup.wait_for(
                lambda s: s["last_summary"] is not None and s["state"] in ("idle", "done"), 180, "the order"
            )
            summary = st["last_summary"]
            events = (tmp_path / "runs" / summary["run_id"] / "events.jsonl").read_text()
            states = [
                json.loads(line)["state"] for line in events.splitlines() if '"primitive_grasp_state"' in line
            ]
            assert states[:3] == ["perceive", "choose", "set_fingers"]
            # no physics judge over zenoh: the machine's outcome; the grasp went through its states
            assert summary["success"] == (states[-1] == "release"), (summary, states)
        finally:
            sup.close()
            s_sup.close()
            s_lab.close()
    finally:
        for p in reversed(procs):
            stop(p)
