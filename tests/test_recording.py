"""``--record``: a run, a grasp and each trial of a campaign recorded for rerun's viewer, read
back with rerun's own tool (``rerun rrd print``), and ``scoopcell view`` finding them."""

from __future__ import annotations

import os
import re
import subprocess
import sys
import time
import urllib.request
from pathlib import Path

import pytest

from tests.conftest import ROOT, run_cli
from tests.peers.zenoh_helpers import free_port


def entities(rrd: Path) -> set[str]:
    """The entity paths a recording holds, as rerun's CLI reads them."""
    out = subprocess.run(
        [sys.executable, "-m", "rerun", "rrd", "print", str(rrd)],
        capture_output=True,
        text=True,
        timeout=60,
        env={**os.environ, "RERUN_ANALYTICS": "0"},
    )
    assert out.returncode == 0, out.stderr[-2000:]
    return set(re.findall(r" - (/[\w/]+)", out.stdout))


ROBOT = {
    "/arm/q",
    "/world/tcp",
    "/world/arm",
    "/gripper",
    "/ft/force_n",
    "/world/items",
    "/camera/image",
    "/events",
}


@pytest.mark.integration
def test_a_recorded_run_holds_the_robot_the_items_the_frames_and_the_events(tmp_path: Path) -> None:
    r = run_cli("run", "--record", "--quiet", "--runs-dir", str(tmp_path), timeout_s=300)
    assert r.returncode == 0, r.stderr[-3000:]
    (run_dir,) = tmp_path.iterdir()
    rrd = run_dir / "recording.rrd"
    assert rrd.is_file() and (run_dir / "events.jsonl").is_file()
    got = entities(rrd)
    assert ROBOT | {"/cell/state", "/world/detected"} <= got, got
    listed = run_cli("view", str(run_dir), "--list")
    assert listed.returncode == 0 and str(rrd) in listed.stdout

    # Without a display, view serves rerun's web viewer on loopback with the recording loaded.
    port = free_port()
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "WAYLAND_DISPLAY")}
    viewer = subprocess.Popen(
        [sys.executable, "-m", "scoopcell.app.cli", "view", str(run_dir), "--port", str(port)],
        cwd=ROOT,
        env=env,
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    try:
        deadline = time.monotonic() + 30.0
        page = None
        while page is None and time.monotonic() < deadline and viewer.poll() is None:
            try:
                page = urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=2).read()
            except OSError:
                time.sleep(0.2)
        assert page is not None and b"<html" in page.lower(), "rerun's web viewer did not answer"
    finally:
        viewer.terminate()
        viewer.wait(10)
    time.sleep(1.0)
    with pytest.raises(OSError):  # the viewer went with scoopcell view, nothing left serving
        urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=2)


@pytest.mark.integration
def test_a_recorded_grasp_and_a_recorded_campaign_leave_one_recording_per_trial(tmp_path: Path) -> None:
    g = run_cli(
        "grasp",
        "config/cells/ssg_iiwa.yaml",
        "--object",
        "metal_bowl",
        "--record",
        "--runs-dir",
        str(tmp_path / "runs"),
    )
    assert g.returncode in (0, 1), g.stderr[-3000:]  # recorded whether it succeeded or not
    (run_dir,) = (tmp_path / "runs").iterdir()
    assert entities(run_dir / "recording.rrd") >= ROBOT

    out = tmp_path / "campaign"
    t = run_cli(
        "trials",
        "config/trials/ssg_exp1.yaml",
        "--object",
        "apple",
        "--object",
        "gelatin_box",
        "--trials-per-condition",
        "1",
        "--workers",
        "2",
        "--record",
        "--out",
        str(out),
        timeout_s=300,
    )
    assert t.returncode in (0, 1), t.stderr[-3000:]
    recordings = sorted((out / "recordings").glob("*.rrd"))
    assert [p.name for p in recordings] == ["trial-0000.rrd", "trial-0001.rrd"]
    assert entities(recordings[1]) >= ROBOT
    one = run_cli("view", str(out), "--trial", "1", "--list")
    assert one.returncode == 0 and "trial-0001.rrd" in one.stdout and "trial-0000" not in one.stdout


def test_view_names_what_it_looked_for(tmp_path: Path) -> None:
    r = run_cli("view", str(tmp_path / "nowhere"))
    assert r.returncode == 2 and "no such run folder or recording" in r.stderr
    empty = tmp_path / "run-1"
    empty.mkdir()
    r = run_cli("view", str(empty))
    assert r.returncode == 2 and "record a run with --record" in r.stderr
