"""Whole tray orders in the simulated cell, through zenoh device clients, judged by physics;
a supervisor's pause and abort from another thread; a short trials campaign."""

from __future__ import annotations

import json
import threading
import time
from pathlib import Path

import pytest
import yaml

from scoopcell.app.campaigns.engine import run_campaign
from scoopcell.app.cli.trials import write_random_menu
from scoopcell.app.runs.run_log import read_events
from scoopcell.app.tray.run import run_tray_task
from scoopcell.app.tray.task import load_task
from scoopcell.app.tray.trials import (
    PICK_CONDITIONS,
    TrialResult,
    classify_failure,
    load_trials,
    plan_trials,
    run_trial,
    summarise,
    tray_successes,
    write_outputs,
)
from scoopcell.behaviors.tray.machine import SAFE_STATES
from scoopcell.planners.tray.cell_spec import ItemCatalogue
from tests.conftest import ROOT, run_cli

TASKS = ROOT / "config" / "tasks"


def _task(tmp_path: Path, sources: dict, order: list, seed: int = 1) -> Path:
    data = yaml.safe_load((TASKS / "tray_assembly.yaml").read_text())
    data.update(cell=str(ROOT / "config/cells/dsg_ur5.yaml"), items=str(ROOT / "config/items/food.yaml"))
    data.update(sources=sources, order=order, seed=seed)
    p = tmp_path / "task.yaml"
    p.write_text(yaml.safe_dump(data))
    return p


@pytest.mark.integration
def test_default_tray_order_places_what_the_physics_confirms(tmp_path: Path) -> None:
    s = run_tray_task(load_task(TASKS / "tray_assembly.yaml"), tmp_path, printer=lambda line: None)
    assert s.final_state == "done"
    run = tmp_path / s.run_id
    events = read_events(run / "events.jsonl")
    assert events[0]["kind"] == "run_started" and events[-1]["kind"] == "run_finished"
    # The controller's own count never claims more than the physics found, line by line.
    physics = sum(line["placed"] for line in s.order)
    assert physics >= 1 and s.placed.get("plate", {}).get("meatball") == 1
    assert sum(1 for e in events if e["kind"] == "placed") >= physics
    # Every item is accounted for: in a container, or reported lost.
    assert set(s.items_final) == {f"meatball_{i}" for i in range(3)}
    summary = json.loads((run / "summary.json").read_text())
    assert summary["placed"] == s.placed and (run / "config.json").exists()


@pytest.mark.integration
@pytest.mark.parametrize(
    ("item", "target", "seed"),
    # Fixed seeds: these tests check that each place strategy can work end to end; the rates
    # over many seeds are what ``scoopcell trials`` measures.
    [("meatball", "plate", 1), ("sausage", "plate", 1), ("meatball", "glass", 1), ("carrot", "bowl", 1)],
)
def test_one_item_order_ends_in_its_container(item: str, target: str, seed: int, tmp_path: Path) -> None:
    path = _task(
        tmp_path,
        {"bin_table": {"item": item, "count": 1}},
        [{"item": item, "count": 1, "target": target}],
        seed,
    )
    s = run_tray_task(load_task(path), tmp_path, printer=lambda line: None)
    assert s.success, (s.order, s.items_final)
    assert s.items_final == {f"{item}_0": target}


def _strategies(run_dir: Path) -> list[str]:
    return [e["pick"] for e in read_events(run_dir / "events.jsonl") if e["kind"] == "strategy"]


@pytest.mark.integration
@pytest.mark.parametrize(
    ("item", "layout", "target", "count", "seed", "strategy"),
    # Fixed seeds: each checks that one pick strategy works end to end through zenoh.
    [
        ("meatball", "free", "plate", 1, 1, "free"),
        ("meatball", "wall", "plate", 1, 1, "wall"),
        ("zucchini", "wall", "plate", 1, 1, "wall"),
        ("meatball", "target", "plate", 1, 4, "target"),
        ("carrot", "cluster", "plate", 3, 2, "multi"),
    ],
)
def test_each_pick_strategy_through_zenoh(
    item: str, layout: str, target: str, count: int, seed: int, strategy: str, tmp_path: Path
) -> None:
    n = 3 if layout in ("target", "cluster") else 1
    path = _task(tmp_path, {"bin_table": {"item": item, "count": n, "layout": layout}},
                 [{"item": item, "count": count, "target": target, "per_grasp": count}], seed)  # fmt: skip
    s = run_tray_task(load_task(path), tmp_path, printer=lambda line: None)
    assert _strategies(tmp_path / s.run_id)[0] == strategy
    assert s.success, (s.not_done, s.items_final)
    where = sorted(s.items_final.values())
    assert where.count(target) == count and where.count("bin_table") == n - count


@pytest.mark.integration
def test_pause_then_abort_from_another_thread_stops_at_a_safe_point(tmp_path: Path) -> None:
    path = _task(tmp_path, {"bin_table": {"item": "meatball", "count": 2}},
                 [{"item": "meatball", "count": 2, "target": "plate"}])  # fmt: skip
    seen: dict = {}

    def supervise(ctl) -> None:
        def run() -> None:
            while ctl.task_state != "pick":
                time.sleep(0.001)
            seen["pause"] = ctl.command("pause")
            deadline = time.monotonic() + 120
            while ctl.state != "paused" and time.monotonic() < deadline:
                time.sleep(0.005)
            seen["paused_state"] = ctl.state
            time.sleep(0.3)  # nothing moves while paused
            seen["still_paused"] = ctl.state
            seen["abort"] = ctl.command("abort")

        threading.Thread(target=run, daemon=True).start()

    s = run_tray_task(load_task(path), tmp_path, printer=lambda line: None, on_controller=supervise)
    assert seen["pause"].ok and seen["paused_state"] == "paused" == seen["still_paused"]
    assert seen["abort"].ok and s.final_state == "idle"
    states = [
        e["state"] for e in read_events(tmp_path / s.run_id / "events.jsonl") if e["kind"] == "transition"
    ]
    before_pause = states[states.index("paused") - 1]
    assert before_pause.removeprefix("running_") in SAFE_STATES  # never mid-pick
    assert "running_lift" in states[: states.index("paused")]  # the pick in progress finished first
    assert states[-2:] == ["aborting", "idle"]
    kinds = [e["kind"] for e in read_events(tmp_path / s.run_id / "events.jsonl")]
    assert "pause_requested" in kinds and "preempted" not in kinds  # paused: nothing to preempt


@pytest.mark.integration
def test_abort_mid_motion_preempts_the_state_and_nothing_more_is_done(tmp_path: Path) -> None:
    path = _task(tmp_path, {"bin_table": {"item": "meatball", "count": 1, "layout": "free"}},
                 [{"item": "meatball", "count": 1, "target": "plate"}])  # fmt: skip

    def supervise(ctl) -> None:
        def run() -> None:
            while ctl.task_state != "transfer":  # the arm is carrying: a long motion
                time.sleep(0.001)
            ctl.command("abort")

        threading.Thread(target=run, daemon=True).start()

    s = run_tray_task(load_task(path), tmp_path, printer=lambda line: None, on_controller=supervise)
    events = read_events(tmp_path / s.run_id / "events.jsonl")
    pre = [e for e in events if e["kind"] == "preempted"]
    assert s.final_state == "idle" and pre and pre[0]["state"] == "running_transfer"
    assert not [e for e in events if e["kind"] == "placed"]  # nothing went on after the abort


@pytest.mark.integration
def test_every_event_of_a_run_is_published_on_zenoh(tmp_path: Path) -> None:
    from scoopcell.devices.zenoh_config import loopback_settings
    from tests.peers.zenoh_helpers import free_port, listening_session

    port = free_port()
    watcher = listening_session(port)
    got: list[dict] = []
    sub = watcher.declare_subscriber(
        "scoopcell/cell1/events", lambda s: got.append(json.loads(s.payload.to_bytes()))
    )
    try:
        path = _task(tmp_path, {"bin_table": {"item": "meatball", "count": 1, "layout": "free"}},
                     [{"item": "meatball", "count": 1, "target": "plate"}])  # fmt: skip
        s = run_tray_task(
            load_task(path),
            tmp_path,
            printer=lambda line: None,
            zenoh_settings=loopback_settings(connect_port=port),
        )
        time.sleep(0.3)
    finally:
        sub.undeclare()
        watcher.close()
    logged = read_events(tmp_path / s.run_id / "events.jsonl")
    seen = {e["seq"] for e in got}
    # Every transition, pick and place after the watcher was matched reached it, in order.
    for kind in ("transition", "strategy", "placed", "run_finished"):
        assert {e["seq"] for e in logged if e["kind"] == kind} <= seen, kind
    assert [e["seq"] for e in got] == sorted(e["seq"] for e in got)


@pytest.mark.integration
def test_trials_campaign_writes_table_8_1(tmp_path: Path) -> None:
    cfg, path = load_trials(ROOT / "config/trials/competition.yaml", None, None)
    cfg = cfg.model_copy(update={"items_under_test": ["meatball"]})
    specs = [s for s in plan_trials(cfg, path, 1) if s.condition in ("free_n1", "plate_n1")]
    results = run_campaign(specs, workers=1, runner=run_trial, successes=tray_successes)
    summary = summarise(results, cfg)
    write_outputs(tmp_path, summary, results, 1)
    assert set(summary["pick"]) == set(PICK_CONDITIONS)
    assert summary["pick"]["free_n1"]["trials"] == 1 and summary["place"]["plate_n1"]["trials"] == 1
    assert summary["pick"]["free_n1"]["success"] == 1  # a free meatball is the easy case
    assert not summary["errors"]
    for f in (
        "results.json",
        "results.csv",
        "results.md",
        "success_per_item_and_strategy.png",
        "cycle_time.png",
    ):
        assert (tmp_path / f).stat().st_size > 0
    assert "thesis" in (tmp_path / "results.md").read_text()


@pytest.mark.integration
def test_trials_run_on_a_local_ray_instance_bound_to_loopback(tmp_path: Path) -> None:
    cfg, path = load_trials(ROOT / "config/trials/competition.yaml", None, None)
    cfg = cfg.model_copy(update={"items_under_test": ["meatball"], "sources": ["bin_table"]})
    specs = [s for s in plan_trials(cfg, path, 1) if s.condition in ("free_n1", "plate_n1")]
    ray_tmp = Path("/tmp") / f"scoopcell-ray-{tmp_path.name[-12:]}"  # Ray's socket paths must stay short
    results = run_campaign(
        specs,
        workers=2,
        ray_address="local",
        ray_temp_dir=ray_tmp,
        runner=run_trial,
        successes=tray_successes,
    )
    assert [r.index for r in results] == [s.index for s in specs]
    assert not [r.error for r in results if r.error]
    # The same trials in this process give the same outcome: the seed decides, not the engine.
    local = run_campaign(specs, workers=1, runner=run_trial, successes=tray_successes)
    assert [(r.picked, r.placed) for r in results] == [(r.picked, r.placed) for r in local]
    session = ray_tmp / "session_latest" / "node_ip_address.json"
    if session.exists():
        assert "127.0.0.1" in session.read_text()


@pytest.mark.integration
def test_the_same_order_runs_on_the_kuka_iiwa_cell(tmp_path: Path) -> None:
    s = run_tray_task(load_task(TASKS / "single_pick_iiwa.yaml"), tmp_path, printer=lambda line: None)
    assert s.success and s.items_final == {"meatball_0": "plate"}


def test_a_menu_given_to_trials_is_tested_whole_and_reported_per_family(tmp_path: Path) -> None:
    """``--items MENU`` puts every item of the menu under test (the competition's own five are
    not in it), and the report counts per shape family with each shortfall's class."""
    menu_path = ROOT / "config/items/menu_broad.yaml"
    cfg, path = load_trials(ROOT / "config/trials/competition.yaml", None, str(menu_path))
    menu = yaml.safe_load(menu_path.read_text())["items"]
    assert cfg.items_under_test == list(menu) and len(menu) >= 12
    assert {spec["shape"] for spec in menu.values()} == {"sphere", "box", "cylinder", "disc"}
    cfg = cfg.model_copy(update={"items_under_test": ["falafel", "brownie"]})
    specs = [s for s in plan_trials(cfg, path, 1) if s.condition == "free_n1"]
    results = [run_trial(s) for s in specs]
    assert {r.item: r.family for r in results} == {"falafel": "sphere", "brownie": "box"}
    for r in results:  # a failure class exactly when it fell short (or squeezed the food)
        assert (r.failure is None) == (r.picked == 1 and not r.damaged), r
    summary = summarise(results, cfg)
    assert set(summary["per_family"]) == {"sphere", "box"}
    assert summary["per_family"]["sphere"]["pick"]["trials"] == 1
    assert sum(summary["failures"].values()) == sum(r.failure is not None for r in results)
    write_outputs(tmp_path, summary, results, 1)
    md = (tmp_path / "results.md").read_text()
    assert "Per shape family" in md and "not_detected" in md


@pytest.mark.parametrize(
    ("phase", "condition", "picked", "placed", "damaged", "events", "seen", "want"),
    [
        ("pick", "free_n1", 1, 1, 0, ["scanned", "in_hand", "placed"], 1, None),
        ("pick", "free_n1", 1, 1, 1, ["scanned", "in_hand", "placed"], 1, "damaged"),
        ("pick", "free_n1", 0, 0, 0, ["scanned"], 0, "not_detected"),
        ("pick", "constrained_n1", 0, 0, 0, ["scanned", "strategy", "line_given_up"], 1, "plan_refused"),
        ("pick", "free_n1", 0, 0, 0, ["scanned", "strategy", "in_hand"], 1, "not_picked"),
        ("pick", "target_n1", 2, 2, 0, ["scanned", "strategy", "in_hand", "placed"], 3, "not_picked"),
        (
            "place",
            "plate_n1",
            1,
            0,
            0,
            ["scanned", "in_hand", "over_target", "place_failed"],
            1,
            "dropped_in_transfer",
        ),
        ("place", "plate_n1", 1, 0, 0, ["scanned", "in_hand", "over_target", "placed"], 1, "missed_target"),
    ],
)
def test_each_shortfall_gets_its_class(phase, condition, picked, placed, damaged, events, seen, want) -> None:
    r = TrialResult(
        0, phase, condition, "x", 0, "bin_table", "plate", 1, picked=picked, placed=placed, damaged=damaged
    )
    assert classify_failure(r, events, seen) == want


@pytest.mark.parametrize(("picked", "placed", "want"), [(1, 1, "not_picked"), (3, 2, "missed_target")])
def test_a_three_item_place_short_of_items_says_whether_they_were_never_picked(picked, placed, want) -> None:
    """Of a three-item order, one came along and was placed: the shortfall is the two never
    picked, not a miss of the target (before: 'missed_target' for both)."""
    r = TrialResult(0, "place", "plate_n3", "x", 0, "bin_table", "plate", 3, picked=picked, placed=placed)
    assert classify_failure(r, ["scanned", "in_hand", "over_target", "placed"], 3) == want


def test_a_random_menu_is_drawn_from_the_seed_and_run(tmp_path: Path) -> None:
    """``--menu random:N`` draws N valid items of every family from the seed (the same seed, the
    same menu), writes them beside the results and runs the protocol on them; a malformed
    value or one given with ``--items`` is refused with its reason."""
    a = write_random_menu("random:30", None, 3, tmp_path / "a")
    b = write_random_menu("random:30", None, 3, tmp_path / "b")
    assert a.read_text() == b.read_text()
    menu = ItemCatalogue.model_validate(yaml.safe_load(a.read_text()))
    assert len(menu.items) == 30 and {s.shape for s in menu.items.values()} == {
        "sphere",
        "box",
        "cylinder",
        "disc",
    }
    assert all(4.0 <= s.compliance.damage_force_n <= 30.0 for s in menu.items.values())
    for bad, items in (("random:0", None), ("menu:3", None), ("random:3", "x.yaml")):
        with pytest.raises(ValueError, match="--menu"):
            write_random_menu(bad, items, 0, tmp_path / "c")
    out = tmp_path / "run"
    done = run_cli(
        "trials", str(ROOT / "config/trials/competition.yaml"), "--menu", "random:2", "--seed", "5",
        "--trials-per-condition", "1", "--workers", "2", "--json", "--quiet", "--out", str(out),
        timeout_s=600.0,
    )  # fmt: skip
    assert done.returncode == 0, done.stderr
    summary = json.loads(done.stdout)
    assert set(summary["per_item"]) == {"random_01", "random_02"}
    assert summary["pick_total"]["trials"] == 2 * (3 + 3)  # free, constrained, target n=1 + 3 for n=3
    assert (out / "menu.yaml").is_file() and (out / "results.md").is_file()
