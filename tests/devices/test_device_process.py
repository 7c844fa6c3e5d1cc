"""``scoopcell device gripper``: the real Dynamixel driver as a zenoh node, in its own process,
talking to the pty bus emulator, driven by a zenoh client."""

from __future__ import annotations

import signal
import subprocess
import sys
import time

import pytest

from scoopcell.devices.errors import DeviceLost
from scoopcell.devices.zenoh_client import GripperClient
from tests.conftest import ROOT
from tests.peers.dxl_bus_emulator import DynamixelBusEmulator, EmulatedMotor
from tests.peers.zenoh_helpers import connecting_session, free_port

REAL_CELL = "config/cells/dsg_ur5_real.yaml"


@pytest.mark.integration
def test_gripper_driver_process_serves_over_zenoh() -> None:
    emu = DynamixelBusEmulator([EmulatedMotor(1, position=2048), EmulatedMotor(2, position=2048)])
    port = free_port()
    proc = subprocess.Popen(
        [sys.executable, "-m", "scoopcell.app.cli", "device", "gripper", "--config", REAL_CELL, "--port", emu.port,
         "--listen", f"tcp/127.0.0.1:{port}", "--cell-id", "dev1"],
        cwd=ROOT, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True,
    )  # fmt: skip
    session = connecting_session(port)
    try:
        assert proc.stderr is not None
        line = ""
        deadline = time.monotonic() + 30
        while "serving" not in line and time.monotonic() < deadline and proc.poll() is None:
            line = proc.stderr.readline()
        assert "DynamixelScoopGripper" in line, line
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
        if proc.poll() is None:
            proc.kill()
            proc.wait()
        if proc.stderr is not None:
            proc.stderr.close()
        session.close()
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
