"""``scoopcell sim`` in one process, a script in another moving arm and gripper through zenoh."""

from __future__ import annotations

import contextlib
import json
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest

from tests.conftest import ROOT
from tests.peers.zenoh_helpers import free_port


@contextlib.contextmanager
def sim_process(args: list[str], serving: str) -> Iterator[subprocess.Popen]:  # type: ignore[type-arg]
    """``scoopcell sim ARGS`` until it says it serves ``serving``; SIGTERM'd (exit 0) after."""
    sim = subprocess.Popen(
        [sys.executable, "-m", "scoopcell.app.cli", "sim", *args],
        cwd=ROOT,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert sim.stderr is not None
        deadline = time.monotonic() + 30
        line = ""
        while "serving" not in line and time.monotonic() < deadline:
            line = sim.stderr.readline()
        assert serving in line, line
        yield sim
    finally:
        sim.send_signal(signal.SIGTERM)
        try:
            assert sim.wait(10) == 0
        finally:
            sim.kill()
            if sim.stderr is not None:
                sim.stderr.close()


@pytest.mark.integration
def test_sim_process_and_client_script() -> None:
    port = free_port()
    with sim_process(
        ["config/cells/dsg_ur5.yaml", "--listen", f"tcp/127.0.0.1:{port}"], "serving arm, gripper, camera, ft"
    ):
        r = subprocess.run(
            [sys.executable, "examples/move_via_zenoh.py", "--connect", f"tcp/127.0.0.1:{port}"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=60,
        )
        assert r.returncode == 0, r.stderr
        assert "moved: done TCP at [0.5, -0.2, 0.15]" in r.stdout
        assert "opened to 0.08 m" in r.stdout


def test_a_task_file_fills_the_sources_it_names() -> None:
    import numpy as np

    from scoopcell.app.tray.run import fill_sources
    from scoopcell.app.tray.sim_process import load_sim_config
    from scoopcell.sim_cell.tray.cell import build_sim_cell

    cell, items, task, seed = load_sim_config(ROOT / "config" / "tasks" / "tray_assembly.yaml")
    assert task is not None and seed == task.seed
    sim = build_sim_cell(cell, items, seed=seed)
    try:
        got = fill_sources(sim.world, task.sources, cell, np.random.default_rng(seed))
        assert {k: len(v) for k, v in got.items()} == {k: f.count for k, f in task.sources.items()}
        pan = cell.container("bin_table")
        for item in got["bin_table"]:
            assert sim.world.item_position(item)[2] > pan.pose.xyz_m[2]  # resting in the pan
    finally:
        sim.close()


@pytest.mark.integration
def test_ssg_bench_served_by_scoopcell_sim_is_grasped_from_another_process(tmp_path: Path) -> None:
    port = free_port()
    args = ["config/cells/ssg_iiwa.yaml", "--object", "metal_bowl", "--listen", f"tcp/127.0.0.1:{port}"]
    with sim_process(args, "SSG bench 'ssg1' serving arm, hand, camera, ft"):
        r = subprocess.run(
            [
                sys.executable,
                "-m",
                "scoopcell.app.cli",
                "grasp",
                "config/cells/ssg_iiwa.yaml",
                "--object",
                "metal_bowl",
                "--connect",
                f"tcp/127.0.0.1:{port}",
                "--runs-dir",
                str(tmp_path),
                "--json",
            ],
            cwd=ROOT,
            capture_output=True,
            text=True,
            timeout=120,
        )
        assert r.returncode == 0, r.stderr[-2000:]
        summary = json.loads(r.stdout.strip().splitlines()[-1])
        assert (
            summary["outcome"] == "done" and summary["held_at_dropoff"] is None
        )  # no physics judge remotely
        assert (tmp_path / summary["run_id"] / "events.jsonl").read_text().count("scoop_grasp_state") == 11
