"""The Net F/T RDT driver against an RDT peer on loopback."""

from __future__ import annotations

import time

import pytest

from scoopcell.devices.ati_netft import AtiNetFt, NetFtConfig, StaleReading
from scoopcell.devices.errors import DeviceError
from tests.peers.netft_emulator import NetFtEmulator


def _until(cond, timeout_s: float = 3.0) -> None:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        try:
            if cond():
                return
        except DeviceError:
            pass
        time.sleep(0.01)
    raise AssertionError("condition not met")


def _raises_status(ft: AtiNetFt) -> bool:
    try:
        ft.wrench()
    except StaleReading:
        return False
    except DeviceError as e:
        return "status" in str(e)
    return False


def test_streams_scales_biases_and_detects_silence() -> None:
    peer = NetFtEmulator()
    try:
        peer.counts = [1_500_000, -2_000_000, 10_000_000, 50_000, 0, -100_000]
        with AtiNetFt(NetFtConfig(host="127.0.0.1", port=peer.port, stale_after_s=0.3)) as ft:
            _until(lambda: ft.wrench().force_n[2] > 0)
            w = ft.wrench()
            assert w.force_n.tolist() == pytest.approx([1.5, -2.0, 10.0])
            assert w.torque_nm.tolist() == pytest.approx([0.05, 0.0, -0.1])
            ft.zero()
            peer.counts = [1_500_000, -2_000_000, 13_000_000, 50_000, 0, -100_000]
            _until(lambda: ft.wrench().force_n[2] > 2.9)
            assert ft.wrench().force_n.tolist() == pytest.approx([0.0, 0.0, 3.0])
            peer.status = 0x80010000  # the sensor flags an error
            _until(lambda: _raises_status(ft))
            peer.status = 0
            peer.paused = True  # the sensor goes silent
            time.sleep(0.5)
            with pytest.raises(StaleReading, match="old"):
                ft.wrench()
        assert peer.bad_requests == 0
    finally:
        peer.close()
