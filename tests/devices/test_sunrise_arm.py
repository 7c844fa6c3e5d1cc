"""The iiwa backend against a stand-in Sunrise application speaking scoopcell-sunrise v1 on
loopback (there is no KUKA controller here: the test checks our side of the protocol)."""

from __future__ import annotations

import threading
import time
from pathlib import Path

import numpy as np
import pytest

from scoopcell.app.config.loading import load_cell
from scoopcell.behaviors.top_down import T_world_tcp_down
from scoopcell.devices.errors import DeviceError, DeviceNotConnectedError, MotionRejected
from scoopcell.devices.kuka.sunrise_arm import SunriseConfig, SunriseIiwaArm
from scoopcell.planners.trajectory import MotionLimits
from scoopcell.sim_cell.tray.cell import make_kinematics
from tests.conftest import ROOT
from tests.peers.sunrise_peer import SunrisePeer


@pytest.fixture()
def iiwa():
    cell = load_cell(ROOT / "config" / "cells" / "dsg_iiwa.yaml")
    kin = make_kinematics(cell)
    peer = SunrisePeer(kin, np.asarray(cell.arm.home_q_rad))
    arm = SunriseIiwaArm(
        SunriseConfig(host="127.0.0.1", port=peer.port), kin, MotionLimits.from_safety(cell.safety)
    )
    arm.connect()
    yield arm, peer, cell
    peer.close()


def test_moves_reach_their_targets_in_the_world_frame(iiwa) -> None:
    arm, peer, cell = iiwa
    T = T_world_tcp_down((0.5, -0.2, 0.2), 0.0)
    r = arm.move_linear(T, speed_m_s=5.0)
    assert r.status == "done"
    np.testing.assert_allclose(arm.tcp_pose()[:3, 3], [0.5, -0.2, 0.2], atol=1e-4)
    lin = next(m for m in peer.log if m["cmd"] == "lin")
    assert lin["pose"][2] == pytest.approx(0.2 - cell.arm.base_pose.xyz_m[2])  # base frame
    assert lin["speed_m_s"] == pytest.approx(cell.safety.max_tcp_speed_m_s)  # clipped
    q = arm.joint_state().q_rad + 0.1
    assert arm.move_joints(q, 0.5).status == "done"
    assert next(m for m in peer.log if m["cmd"] == "ptp")["rel_speed"] == 0.5


def test_guarded_move_stops_on_force_and_stop_works_from_another_thread(iiwa) -> None:
    arm, peer, _ = iiwa
    T = arm.tcp_pose()
    T[2, 3] -= 0.08
    threading.Timer(0.1, lambda: peer.force.__setitem__(2, 20.0)).start()
    assert arm.guarded_move_linear(T, 10.0, 0.05).status == "contact"
    peer.force[:] = 0
    peer.move_time_s = 2.0
    out = []
    t = threading.Thread(target=lambda: out.append(arm.move_joints(arm.joint_state().q_rad + 0.2)))
    t.start()
    time.sleep(0.2)
    arm.stop()
    t.join(3.0)
    assert out[0].status == "stopped"


def test_refusals(iiwa, tmp_path: Path) -> None:
    arm, peer, _ = iiwa
    n = len(peer.log)
    with pytest.raises(MotionRejected):
        arm.move_joints(np.full(7, 3.5))
    with pytest.raises(MotionRejected, match="out of reach"):
        arm.move_linear(T_world_tcp_down((2.0, 0.0, 0.3), 0.0))
    assert not [m for m in peer.log[n:] if m["cmd"] in ("ptp", "lin")]
    peer.safety = "protective_stop"
    with pytest.raises(DeviceError, match="protective_stop"):
        arm.move_joints(arm.joint_state().q_rad)
    peer.close()
    with pytest.raises((DeviceNotConnectedError, DeviceError)):
        arm.joint_state()
