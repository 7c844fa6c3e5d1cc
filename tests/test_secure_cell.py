"""The shipped secure configuration (config/zenoh/secure/): zenoh's user-password authentication
and access control, three kinds of peer on loopback. The supervisor commands the cell and the
controller drives the simulated cell's devices; a peer without credentials, with a wrong
password or with a device's identity can neither start nor estop the cell nor call a device,
and the cell's state does not change."""

from __future__ import annotations

import json
import time
from pathlib import Path

import pytest
import zenoh

from scoopcell.devices.zenoh_config import ZenohSettings, make_zenoh_config
from tests.conftest import ROOT
from tests.peers.zenoh_helpers import free_port
from tests.supervision import Supervisor, scoopcell, stop, task_file, wait_for_text

SECURE = ROOT / "config" / "zenoh" / "secure"


def session(port: int, config: Path | None) -> zenoh.Session:
    return zenoh.open(
        make_zenoh_config(
            ZenohSettings(listen=["tcp/127.0.0.1:0"], connect=[f"tcp/127.0.0.1:{port}"], config_file=config)
        )
    )


def answered(s: zenoh.Session, key: str, body: object = None) -> bool:
    payload = json.dumps(body).encode() if body is not None else b""
    return any(r.ok is not None for r in s.get(key, payload=payload, timeout=1.5))


@pytest.mark.integration
def test_only_the_supervisor_commands_and_only_the_controller_drives_the_devices(tmp_path: Path) -> None:
    task = task_file(
        tmp_path,
        {"bin_table": {"item": "meatball", "count": 2}},
        [{"item": "meatball", "count": 1, "target": "plate"}],
    )
    port = free_port()
    ctl_log, sim_log = tmp_path / "serve.log", tmp_path / "sim.log"
    serve = scoopcell(
        "serve",
        str(task),
        "--zenoh-config",
        str(SECURE / "controller.json5"),
        "--listen",
        f"tcp/127.0.0.1:{port}",
        log=ctl_log,
    )
    sim = None
    sessions: list[zenoh.Session] = []
    try:
        wait_for_text(ctl_log, "commands on scoopcell/cell1/cmd/*")
        sim = scoopcell(
            "sim",
            str(task),
            "--zenoh-config",
            str(SECURE / "sim.json5"),
            "--connect",
            f"tcp/127.0.0.1:{port}",
            log=sim_log,
        )
        wait_for_text(sim_log, "serving arm")
        s_sup = session(port, SECURE / "supervisor.json5")
        sessions.append(s_sup)
        sup = Supervisor(s_sup, "cell1")
        sup.wait_for(
            lambda s: all(d["present"] for d in s["devices"].values()), 30.0, "every device, through the ACL"
        )

        wrong = tmp_path / "wrong.json5"
        wrong.write_text('{transport: {auth: {usrpwd: {user: "supervisor", password: "guess"}}}}')
        intruders = {
            "no credentials": None,
            "a wrong password": wrong,
            "the arm's identity": SECURE / "arm.json5",
        }
        move = {"args": {"q_rad": [0.3, -1.2, 1.2, -1.571, -1.571, 0.0]}}
        for who, config in intruders.items():
            s = session(port, config)
            sessions.append(s)
            time.sleep(0.5)
            for verb, body in (
                ("start", {"order": [{"item": "meatball", "count": 1, "target": "plate"}]}),
                ("estop", None),
            ):
                assert not answered(s, f"scoopcell/cell1/cmd/{verb}", body), f"{who} could {verb} the cell"
            assert not answered(s, "scoopcell/cell1/dev/arm/rpc/move_joints", move), (
                f"{who} could move the arm"
            )
            assert not answered(s, "scoopcell/cell1/dev/arm/rpc/joint_state"), f"{who} could read the arm"
        state = sup.state()
        assert state["state"] == "idle" and state["run_id"] is None, state
        assert not (tmp_path / "runs").exists()  # no order was started
        # the supervisor cannot call a device either: only the controller does
        assert not answered(s_sup, "scoopcell/cell1/dev/arm/rpc/joint_state")

        # and the cell works for the one allowed to command it
        assert sup.cmd("start", {"order": [{"item": "meatball", "count": 1, "target": "plate"}]})["ok"]
        assert (
            sup.wait_for(lambda s: s["state"] in ("done", "idle", "fault"), 120.0, "the order's end")["state"]
            == "done"
        )
    finally:
        for s in sessions:
            s.close()
        if sim is not None:
            stop(sim)
        stop(serve)
