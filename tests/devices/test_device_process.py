"""``scoopcell device gripper``: the real Dynamixel driver as a zenoh node, in its own process,
talking to the pty bus emulator, driven by a zenoh client."""

from __future__ import annotations

import contextlib
import signal
import subprocess
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import numpy as np
import pytest
import zenoh

from scoopcell.devices.errors import DeviceLost
from scoopcell.devices.interfaces import CameraIntrinsics
from scoopcell.devices.zenoh_client import DepthCameraClient, GripperClient, ScoopHandClient
from tests.conftest import ROOT
from tests.peers.dxl_bus_emulator import DynamixelBusEmulator, EmulatedMotor
from tests.peers.realsense_recording import write_recording
from tests.peers.zenoh_helpers import connecting_session, free_port

REAL_CELL = "config/cells/dsg_ur5_real.yaml"
SSG_REAL = "config/cells/ssg_iiwa_real.yaml"


@contextlib.contextmanager
def _served(
    args: list[str], config: str, cell_id: str
) -> Iterator[tuple[subprocess.Popen[str], zenoh.Session, str]]:
    """``scoopcell device ARGS --config CONFIG`` as a process, a session connected to it, and
    the driver's "serving" line; both closed after."""
    port = free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "scoopcell.app.cli", "device", *args, "--config", config,
         "--listen", f"tcp/127.0.0.1:{port}", "--cell-id", cell_id],
        cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    session = connecting_session(port)
    try:
        assert proc.stderr is not None
        line = ""
        deadline = time.monotonic() + 30
        while "serving" not in line and time.monotonic() < deadline and proc.poll() is None:
            line = proc.stderr.readline()
        yield proc, session, line
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        if proc.stderr is not None:
            proc.stderr.close()
        session.close()


@pytest.mark.integration
def test_gripper_driver_process_serves_over_zenoh() -> None:
    emu = DynamixelBusEmulator([EmulatedMotor(1, position=2048), EmulatedMotor(2, position=2048)])
    try:
        with _served(["gripper", "--port", emu.port], REAL_CELL, "dev1") as (proc, session, serving):
            assert "DynamixelScoopGripper" in serving, serving
            g = GripperClient(session, "dev1", "gripper", call_timeout_s=5.0)
            assert g.wait_alive(10.0)
            s = g.open(0.09)
            assert s.opening_m == pytest.approx(0.09, abs=0.005)
            assert emu.motors[1].get("position", 4) > 2300  # the emulated motor really turned
            assert g.close(0.5).opening_m < 0.01
            proc.send_signal(signal.SIGKILL)
            proc.wait(5)
            time.sleep(0.3)
            with pytest.raises(DeviceLost):
                g.state()
            g.disconnect()
    finally:
        emu.close()


def test_device_without_a_configured_backend_is_bad_input() -> None:
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "scoopcell.app.cli",
            "device",
            "gripper",
            "--config",
            "config/cells/dsg_ur5.yaml",
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert r.returncode == 2 and "no devices.gripper section" in r.stderr


@pytest.mark.integration
def test_the_ssg_hand_driver_serves_from_the_real_bench_file() -> None:
    """``scoopcell device hand``: the four-motor driver of the SSG bench file, on the pty bus."""
    zero = {1: 2048, 2: 2048, 3: 3000, 4: 3000}
    emu = DynamixelBusEmulator([EmulatedMotor(i, position=zero[i], model=1020) for i in (1, 2, 3, 4)])
    try:
        with _served(["hand", "--port", emu.port], SSG_REAL, "ssgdev") as (_, session, serving):
            assert "DynamixelScoopHand" in serving
            hand = ScoopHandClient(session, "ssgdev", "hand", call_timeout_s=5.0)
            assert hand.wait_alive(10.0)
            s = hand.set_dovetails(0.3, -0.2)
            assert s.dovetail_rad == pytest.approx((0.3, -0.2), abs=0.025)  # within the driver's 15 ticks
            assert emu.motors[1].get("goal", 4) == round(2048 + 0.3 * 651.9)  # the bench file's calibration
            assert hand.close_scoop(1.0).scoop_rad > 0.5
            hand.disconnect()
    finally:
        emu.close()


@pytest.mark.integration
def test_the_realsense_driver_serves_a_recording_from_the_real_bench_file(tmp_path: Path) -> None:
    """``scoopcell device camera --playback``: the RealSense backend of the bench file, playing
    a recording librealsense's software device wrote, as the bench's depth-camera node."""
    depth = np.full((240, 320), 900, np.uint16)
    color = np.zeros((240, 320, 3), np.uint8)
    cam = CameraIntrinsics(320, 240, 250.0, 250.0, 160.0, 120.0)
    rec = write_recording(tmp_path / "bench.db3", depth, color, cam, cam, (0.0, 0.0, 0.0))
    with _served(["camera", "--playback", str(rec)], SSG_REAL, "ssgdev") as (_, session, serving):
        assert "RealSenseDepthCamera" in serving
        client = DepthCameraClient(session, "ssgdev", "camera", call_timeout_s=5.0)
        assert client.wait_alive(10.0)
        f = client.read_rgbd()
        assert float(np.median(f.depth_m)) == pytest.approx(0.9, abs=1e-3)
        assert f.T_world_camera[:3, 3] == pytest.approx([0.45, -0.50, 0.70])  # the bench file's pose
        client.disconnect()
