"""The cell service in-process (sim nodes, the controller and a supervisor on three zenoh
sessions): refusals of bad and out-of-state commands, operator gates, and faults when a
device vanishes or misbehaves — and a completed order after it is back and ``resume`` is sent."""

from __future__ import annotations

import json
import random
import time
from pathlib import Path

import pytest

from tests.supervision import in_process_cell, task_file

ONE_MEATBALL = (
    {"bin_table": {"item": "meatball", "count": 1, "layout": "free"}},
    [{"item": "meatball", "count": 1, "target": "plate"}],
)


def _bad_commands(rng: random.Random) -> list[tuple[str, bytes]]:
    """Malformed payloads and commands that do not fit an idle cell."""
    good_line = {"item": "meatball", "count": 1, "target": "plate"}
    fixed: list[tuple[str, object]] = [
        ("start", {}),
        ("start", {"order": []}),
        ("start", {"order": "three carrots"}),
        ("start", {"order": [{"item": "meatball"}]}),
        ("start", {"order": [{**good_line, "count": "one"}]}),
        ("start", {"order": [{**good_line, "count": -1}]}),
        ("start", {"order": [{**good_line, "count": 10**12}]}),
        ("start", {"order": [{**good_line, "count": 1.5}]}),
        ("start", {"order": [{**good_line, "item": "unicorn"}]}),
        ("start", {"order": [{**good_line, "target": "bin_table"}]}),  # a source, not a target
        ("start", {"order": [{**good_line, "target": "moon"}]}),
        ("start", {"order": [{**good_line, "count": 5}]}),  # more than the sources hold
        ("start", {"order": [{**good_line, "per_grasp": 99}]}),
        ("start", {"order": [good_line] * 51}),
        ("start", {"order": [{**good_line, "speed": 9}]}),
        ("start", {"order": [good_line], "colour": "red"}),
        ("start", {"order": [good_line], "sources": "all of them"}),
        ("start", {"order": [good_line], "sources": {"bin_table": {"item": "meatball", "count": "x"}}}),
        ("start", {"resume": 42}),
        ("start", {"resume": "/nonexistent/run"}),
        ("start", {"resume": "run-x", "order": [good_line]}),
        ("pause", {}),  # nothing runs
        ("resume", {}),
        ("abort", {}),
        ("confirm", {}),  # nothing waits
        ("confirm", {"override": "succeeded"}),
        ("confirm", {"override": 3}),
        ("pause", {"now": True}),
        ("status", {"verbose": 1}),
        ("launch", {}),
        ("reset", {}),
    ]
    out = [(verb, json.dumps(body).encode()) for verb, body in fixed]
    out += [("start", b"not json"), ("start", b"\xff\xfe\x00"), ("start", b"[1, 2, 3]"), ("start", b"null")]
    out += [("start", b'"a string"'), ("start", b"{" * 5000), ("start", b" " + b"x" * 70_000)]
    out += [("start", b'{"order": [{"item": "meatball", "count": NaN, "target": "plate"}]}')]
    for _ in range(260):  # and random bytes and random JSON to every verb
        verb = rng.choice(["start", "pause", "resume", "abort", "confirm", "reset", "status", "nope"])
        kind = rng.random()
        if kind < 0.4:
            raw = bytes(rng.randrange(256) for _ in range(rng.randrange(1, 200)))
            if raw.strip() == b"":
                raw = b"\x00"
        elif kind < 0.7:
            raw = json.dumps([rng.random() for _ in range(rng.randrange(1, 20))]).encode()
        else:
            raw = json.dumps({f"f{rng.randrange(9)}": rng.random()}).encode()
        out.append((verb, raw))
    return out


def _refusable(verb: str, raw: bytes) -> bool:
    """Every command above must be refused (a status with junk fields too)."""
    return True


@pytest.mark.integration
def test_hundreds_of_bad_commands_are_refused_and_move_nothing(tmp_path: Path) -> None:
    sources, order = ONE_MEATBALL
    with in_process_cell(task_file(tmp_path, sources, order)) as c:
        before = c.sup.state()
        t_world, q = c.sim.world.time_s, c.sim.arm.joint_state().q_rad.copy()
        cmds = _bad_commands(random.Random(7))
        assert len(cmds) > 280
        for verb, raw in cmds:
            reply = c.sup.cmd(verb, raw=raw)
            assert reply["ok"] is False, (verb, raw[:80], reply)
            assert isinstance(reply["error"], str) and len(reply["error"]) > 8, (verb, raw[:80])
            assert reply["state"]["state"] == "idle"
        after = c.sup.state()
        assert after["state"] == before["state"] == "idle" and after["run_id"] is None
        assert c.sim.world.time_s == t_world  # not one physics step: nothing moved
        assert (c.sim.arm.joint_state().q_rad == q).all()
        assert not (tmp_path / "runs").exists()  # no order was started
        # The cell is still good for a real order afterwards.
        assert c.sup.cmd("start", {"order": order})["ok"]
        c.sup.wait_state("done", 120)


def test_status_queries_answer_without_publishing_state(tmp_path: Path) -> None:
    """``state`` goes out when the state changes, not once per ``status`` query (a 500/s status
    flood made every subscriber take 500 samples/s)."""
    sources, order = ONE_MEATBALL
    with in_process_cell(task_file(tmp_path, sources, order)) as c:
        seen: list[dict] = []
        sub = c.sup.session.declare_subscriber(
            "scoopcell/cell1/state", lambda s: seen.append(json.loads(s.payload.to_bytes()))
        )
        try:
            time.sleep(0.3)
            n0 = len(seen)
            for _ in range(100):
                assert c.sup.cmd("status")["state"]["state"] == "idle"
            time.sleep(0.3)
            assert len(seen) == n0  # a hundred answers, no publication
            assert c.sup.cmd("pause")["ok"] is False  # a refused command changes nothing either…
            time.sleep(0.3)
            assert len(seen) == n0
            c.sup.cmd("start", {"order": order})
            c.sup.wait_state("done", 120)
            time.sleep(0.3)
            assert len(seen) > n0  # …but an order's changes are published
        finally:
            sub.undeclare()


@pytest.mark.integration
def test_operator_gate_waits_for_confirm_and_override(tmp_path: Path) -> None:
    sources = {"bin_table": {"item": "meatball", "count": 1, "layout": "free"}}
    order = [{"item": "meatball", "count": 1, "target": "plate"}]
    # Run at high: the strategy choice (requires high) and the lift (full) need an operator;
    # the rest (off) does not.
    gates = {"choose": "high", "lift.succeeded": "full"}
    path = task_file(tmp_path, sources, order, autonomy={"level": "high", "require": gates})
    with in_process_cell(path) as c:
        assert c.sup.cmd("start", {"order": order})["ok"]
        st = c.sup.wait_for(lambda s: s["waiting"] is not None, 120, "the gate")
        assert st["state"] == "running_choose"
        assert st["waiting"] == {
            "state": "choose",
            "outcome": "succeeded",
            "allowed": ["succeeded", "failed"],
        }
        assert c.arm_still()  # it waits, and nothing moves meanwhile
        r = c.sup.cmd("confirm", {"override": "placed"})
        assert not r["ok"] and "not possible" in r["error"]
        # Override: reject the strategy; the cell goes round (home, approach, scan) and asks again.
        assert c.sup.cmd("confirm", {"override": "failed"})["ok"]
        c.sup.wait_for(lambda s: s["waiting"] is not None and s["seq"] > st["seq"] + 5, 120, "the gate again")
        assert c.sup.cmd("confirm")["ok"]
        st = c.sup.wait_for(
            lambda s: s["waiting"] is not None and s["state"] == "running_lift", 120, "lift gate"
        )
        assert c.arm_still()  # holding the lifted item, waiting
        assert c.sup.cmd("confirm")["ok"]
        assert not c.sup.cmd("confirm")["ok"]  # answered: nothing waits any more
        done = c.sup.wait_state("done", 120)
        assert done["order"][0]["placed"] == 1
        assert c.placed().get("plate") == 1
        kinds = [e["kind"] for e in c.sup.events]
        assert kinds.count("gate_waiting") >= 2 and "gate_confirmed" in kinds


def _wait_event(c, kind: str, timeout_s: float = 120.0, **match: object) -> None:
    import time

    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if any(
            e.get("kind") == kind and all(e.get(k) == v for k, v in match.items()) for e in list(c.sup.events)
        ):
            return
        time.sleep(0.005)
    raise AssertionError(f"no {kind} {match} event; got {[e.get('kind') for e in c.sup.events][-30:]}")


@pytest.mark.integration
def test_each_device_lost_mid_order_faults_and_resume_completes(tmp_path: Path) -> None:
    """The arm vanishes while carrying, the gripper while picking, the camera while scanning;
    each time the cell faults with the arm stopped, refuses resume until the device is back,
    then recovers (what the scoops hold goes back to its source) and finishes the order."""
    # One item per source, clear of the walls (free picks): this checks the fault handling,
    # not the pick success rate (target picks among neighbours sometimes take two).
    sources = {
        "bin_table": {"item": "meatball", "count": 1, "layout": "free"},
        "bin_mid_shelf": {"item": "sausage", "count": 1, "layout": "free"},
        "bin_top_shelf": {"item": "carrot", "count": 1, "layout": "free"},
    }
    order = [
        {"item": "meatball", "count": 1, "target": "glass"},
        {"item": "sausage", "count": 1, "target": "plate"},
        {"item": "carrot", "count": 1, "target": "plate"},
    ]
    with in_process_cell(task_file(tmp_path, sources, order, retries=5)) as c:
        assert c.sup.cmd("start", {"order": order})["ok"]
        for n, (device, when) in enumerate(
            [("arm", "running_transfer"), ("gripper", "running_pick"), ("camera", "running_scan")]
        ):
            _wait_event(c, "transition", state=when) if n == 0 else None
            if n > 0:
                c.sup.events.clear()
                _wait_event(c, "transition", state=when)
            assert c.sup.sim_fault(device, "vanish")["ok"]
            st = c.sup.wait_state("fault", 30)
            assert device in st["fault"] and st["devices"][device]["present"] is False
            assert c.arm_still(), f"the arm moves after the {device} was lost"
            r = c.sup.cmd("resume")
            assert not r["ok"] and f"the {device} is not present" in r["error"]
            assert c.sup.sim_fault(device, "clear")["ok"]
            c.sup.wait_for(lambda s, d=device: s["devices"][d]["present"], 20, f"{device} back")
            assert c.sup.cmd("resume")["ok"]
        done = c.sup.wait_state("done", 240)
        assert [line["placed"] for line in done["order"]] == [1, 1, 1], done["last_summary"]
        where = {i["kind"]: i["where"] for i in c.sup.sim_items()}
        assert where == {"meatball": "glass", "sausage": "plate", "carrot": "plate"}, where


@pytest.mark.integration
def test_a_stale_camera_and_a_motor_error_fault_the_cell_until_cleared(tmp_path: Path) -> None:
    sources, order = ONE_MEATBALL
    with in_process_cell(task_file(tmp_path, sources, order)) as c:
        assert c.sup.cmd("start", {"order": order})["ok"]
        c.sup.wait_for(lambda s: s["state"].startswith("running"), 30, "running")
        assert c.sup.sim_fault("camera", "stale_frames")["ok"]
        st = c.sup.wait_state("fault", 30)
        assert "no fresh frame" in st["fault"] and c.arm_still()
        # The fault may come first from a failed frame read, before the health topic says so:
        # resume asks every device itself.
        r = c.sup.cmd("resume")
        assert not r["ok"] and "no fresh frame" in r["error"]
        assert c.sup.sim_fault("camera", "clear")["ok"]
        c.sup.wait_for(lambda s: s["devices"]["camera"]["error"] is None, 10, "camera well")
        assert c.sup.cmd("resume")["ok"]
        c.sup.wait_for(lambda s: s["state"].startswith("running"), 30, "running again")
        assert c.sup.sim_fault("gripper", "motor_error")["ok"]
        st = c.sup.wait_state("fault", 30)
        assert "hardware error overload" in st["fault"]
        r = c.sup.cmd("resume")
        assert not r["ok"] and "overload" in r["error"]
        assert c.sup.sim_fault("gripper", "clear")["ok"]
        c.sup.wait_for(lambda s: s["devices"]["gripper"]["error"] is None, 10, "gripper well")
        assert c.sup.cmd("resume")["ok"]
        assert c.sup.wait_state("done", 120)["order"][0]["placed"] == 1
        assert c.placed().get("plate") == 1
