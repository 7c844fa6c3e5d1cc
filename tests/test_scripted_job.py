"""The scripted first job runs end to end in the simulated cell, judged by physics."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from app.config import load_task
from app.run_log import read_events
from app.scripted_run import run_scripted_task
from tests.conftest import ROOT

TASK = ROOT / "config" / "tasks" / "scripted_pick.yaml"


@pytest.mark.integration
@pytest.mark.parametrize(("item", "seed"), [("meatball", 1), ("cookie", 2), ("sausage", 3)])
def test_item_ends_on_the_plate(item: str, seed: int, tmp_path: Path) -> None:
    resolved = load_task(TASK, overrides={"item": item, "seed": seed})
    s = run_scripted_task(resolved, tmp_path, printer=lambda line: None)
    assert s.success, s.failure
    assert s.phases[-1] == "retreated"
    run = tmp_path / s.run_id
    events = read_events(run / "events.jsonl")
    assert events[0]["kind"] == "run_started" and events[-1]["kind"] == "run_finished"
    assert {"touched", "closed", "released"} <= {e.get("phase") for e in events}
    assert [e["state"] for e in events if e["kind"] == "transition"] == ["homing", "running", "done"]
    summary = json.loads((run / "summary.json").read_text())
    assert summary["success"] is True and summary["item"] == item
    config = json.loads((run / "config.json").read_text())
    assert config["task"]["seed"] == seed and "meatball" in config["items"]["items"]


@pytest.mark.integration
def test_same_seed_same_outcome(tmp_path: Path) -> None:
    resolved = load_task(TASK, overrides={"seed": 5})
    a = run_scripted_task(resolved, tmp_path / "a", printer=lambda line: None)
    b = run_scripted_task(resolved, tmp_path / "b", printer=lambda line: None)
    assert a.item_final_xyz_m == b.item_final_xyz_m
    assert a.sim_time_s == b.sim_time_s


@pytest.mark.integration
def test_empty_bin_is_reported_not_faked(sim, cell, items) -> None:
    """Nothing in the source pan: the scan finds nothing, the skill says so and goes home."""
    import numpy as np

    from behaviors.scripted_pick_place import PickPlaceGeometry, scripted_pick_place

    src, dst = cell.container("bin_table"), cell.container("plate")
    geometry = PickPlaceGeometry(
        source_xy_m=src.pose.xyz_m[:2],
        source_floor_z_m=src.pose.xyz_m[2],
        target_xy_m=dst.pose.xyz_m[:2],
        target_floor_z_m=dst.pose.xyz_m[2],
        T_tcp_camera=cell.gripper.T_tcp_camera(),
        max_opening_m=0.14,
        source_half_size_m=(0.15, 0.12),
        source_floor_rgb=src.rgba[:3],
    )
    home = np.asarray(cell.arm.home_q_rad)
    out = scripted_pick_place(sim.arm, sim.gripper, sim.camera, home, items.get("meatball"), geometry)
    assert not out.completed and "no item" in (out.failure or "")
    assert "descend" not in out.phases
    np.testing.assert_allclose(sim.arm.joint_state().q_rad, home, atol=5e-3)


@pytest.mark.integration
def test_a_failed_run_exits_1_with_the_reason(tmp_path: Path) -> None:
    """An item as white as the pan floor: the run fails honestly (exit 1, success false, a reason)."""
    import yaml

    items = yaml.safe_load((ROOT / "config" / "items" / "food.yaml").read_text())
    items["items"]["meatball"]["colour_rgb"] = [242, 242, 242]
    items_path = tmp_path / "items.yaml"
    items_path.write_text(yaml.safe_dump(items))
    task = yaml.safe_load(TASK.read_text())
    task.update(items=str(items_path), cell=str(ROOT / "config" / "cells" / "dsg_ur5.yaml"))
    task_path = tmp_path / "task.yaml"
    task_path.write_text(yaml.safe_dump(task))
    r = subprocess.run(
        [sys.executable, "-m", "app.cli", "run", str(task_path), "--json", "--runs-dir", str(tmp_path / "runs")],
        capture_output=True, text=True, cwd=ROOT,
    )  # fmt: skip
    out = json.loads(r.stdout)
    assert r.returncode == 1 and out["success"] is False and out["failure"]


@pytest.mark.slow
def test_all_items_over_many_seeds(tmp_path: Path) -> None:
    """The five items × 6 seeds; run with ``pytest -m slow``. Measured here: 30/30."""
    ok = 0
    for item in ("meatball", "cookie", "carrot", "sausage", "zucchini"):
        for seed in range(1, 7):
            s = run_scripted_task(
                load_task(TASK, {"item": item, "seed": seed}), tmp_path, printer=lambda line: None
            )
            ok += int(s.success)
    assert ok >= 27
