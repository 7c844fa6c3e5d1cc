"""Freedrive demonstrations on the real UR5 (``demos record --freedrive``): the recorder puts
the arm in teach mode, takes the TCP and the hand at its rate while the operator moves the arm,
holds the arm while the hand closes on ``c``, and writes the episode the dataset reads back.

The hand is the real Dynamixel driver against the Protocol 2.0 bus emulator on a
pseudo-terminal. There is no URSim here: the arm is ``URRtdeArm`` against a stand-in for
ur-rtde's two interfaces whose joints follow an operator's scripted hand while teach mode is on
and stay put while it is off. The keys come from a file, or from a real pseudo-terminal."""

from __future__ import annotations

import os
import threading
import time
from collections.abc import Callable, Iterator
from pathlib import Path

import numpy as np
import pytest

from scoopcell.app.cli.main import main
from scoopcell.app.primitives.dataset import read_dataset, write_dataset
from scoopcell.app.primitives.freedrive import (
    FREEDRIVE_KEYS,
    FreedriveAborted,
    FreedriveSession,
    FreedriveSettings,
)
from scoopcell.app.primitives.teleop import FileKeys, TerminalKeys
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.devices.dynamixel.ssg_hand import DynamixelScoopHand
from scoopcell.devices.ur.rtde_arm import URConfig, URRtdeArm, pose_vector
from scoopcell.planners.primitives.object_model import object_frame
from scoopcell.planners.primitives.pregrasp import pose_vector as pregrasp_vector
from scoopcell.planners.trajectory import MotionLimits
from scoopcell.sim_cell.scoop_grasp.bench import ssg_kinematics
from tests.conftest import ROOT
from tests.devices import test_dynamixel_ssg_hand as hand_test
from tests.peers.dxl_bus_emulator import DynamixelBusEmulator

bus = hand_test.bus  # the hand driver test's bus emulator, its four motors at their zero ticks
ZERO = hand_test.ZERO
CELL = ROOT / "config" / "cells" / "ssg_ur5_primitives_real.yaml"
RATE_HZ = 50


class FakeClock:
    """The session's clock: ``sleep`` advances it (the recording runs as fast as it can)."""

    def __init__(self) -> None:
        self.t = 0.0

    def __call__(self) -> float:
        return self.t

    def sleep(self, dt: float) -> None:
        self.t += dt


class OperatorRobot:
    """The arm the stand-in interfaces report: in teach mode its joints are where the
    operator's hand puts them (``hand_q(t)``); out of it they stay where they were."""

    def __init__(self, q0: np.ndarray, hand_q: Callable[[float], np.ndarray], clock: FakeClock) -> None:
        self.q, self.hand_q, self.clock = q0.copy(), hand_q, clock
        self.teaching = False
        self.calls: list[tuple[str, float]] = []
        self.vanish_at_s: float | None = None

    def joints(self) -> np.ndarray:
        if self.vanish_at_s is not None and self.clock.t >= self.vanish_at_s:
            raise RuntimeError("RTDE receive: connection lost")
        if self.teaching:
            self.q = self.hand_q(self.clock.t)
        return self.q


class StandInControl:
    def __init__(self, robot: OperatorRobot) -> None:
        self.r = robot

    def teachMode(self) -> bool:
        self.r.calls.append(("teachMode", self.r.clock.t))
        self.r.teaching = True
        return True

    def endTeachMode(self) -> bool:
        self.r.calls.append(("endTeachMode", self.r.clock.t))
        if self.r.teaching:
            self.r.q = self.r.hand_q(self.r.clock.t)  # where the operator left it
        self.r.teaching = False
        return True

    def setTcp(self, pose: list[float]) -> None:
        self.r.calls.append(("setTcp", self.r.clock.t))

    def stopScript(self) -> None:
        pass

    def disconnect(self) -> None:
        pass


class StandInReceive:
    def __init__(self, robot: OperatorRobot, kin) -> None:  # type: ignore[no-untyped-def]
        self.r, self.kin = robot, kin
        self.T_base_world = np.linalg.inv(kin.T_world_base)

    def getActualTCPPose(self) -> list[float]:
        return pose_vector(self.T_base_world @ self.kin.fk(self.r.joints()))

    def getSafetyMode(self) -> int:
        return 1

    def isProtectiveStopped(self) -> bool:
        return False

    def isEmergencyStopped(self) -> bool:
        return False

    def disconnect(self) -> None:
        pass


def _devices(bus: DynamixelBusEmulator) -> tuple[URRtdeArm, DynamixelScoopHand, OperatorRobot, FakeClock]:
    """The real bench file's arm (against the stand-in) and hand (against the emulator), not
    connected; the operator's hand moves the TCP 10 cm toward the object and 15 cm down in
    2 s (on the fake clock), then holds."""
    cell = load_ssg_cell(CELL)
    kin = ssg_kinematics(cell)
    q_home = np.asarray(cell.arm.home_q_rad, dtype=float)
    T_pre = kin.fk(q_home)
    T_pre[:3, 3] += [0.10, 0.0, -0.15]
    q_pre = kin.ik(T_pre, q_home).q_rad
    clock = FakeClock()

    def hand_q(t: float) -> np.ndarray:
        return q_home + min(t / 2.0, 1.0) * (q_pre - q_home)

    robot = OperatorRobot(q_home, hand_q, clock)
    arm = URRtdeArm(
        URConfig(host="192.0.2.10"),
        kin,
        MotionLimits.from_safety(cell.safety),
        cell.gripper.T_flange_tcp(),
        control_factory=lambda host: StandInControl(robot),
        receive_factory=lambda host: StandInReceive(robot, kin),
    )
    return arm, hand_test._hand(bus), robot, clock  # the hand calibrated as in its driver's test


@pytest.fixture()
def bench(
    bus: DynamixelBusEmulator,
) -> Iterator[tuple[URRtdeArm, DynamixelScoopHand, OperatorRobot, FakeClock]]:
    """``_devices``, connected."""
    arm, hand, robot, clock = _devices(bus)
    with arm, hand:
        yield arm, hand, robot, clock


def _keys(tmp_path: Path, *timed: tuple[float, str]) -> FileKeys:
    path = tmp_path / "keys.jsonl"
    path.write_text("".join(f'{{"t_s": {t}, "key": "{k}"}}\n' for t, k in timed), encoding="utf-8")
    return FileKeys(path, FREEDRIVE_KEYS)


def _object_cloud() -> np.ndarray:
    """A 6 × 4 × 5 cm box's top and near side at (0.55, 0.05) on the table (world, m)."""
    g = np.linspace(-0.5, 0.5, 12)
    top = np.array([[0.55 + 0.06 * a, 0.05 + 0.04 * b, 0.05] for a in g for b in g])
    side = np.array([[0.52, 0.05 + 0.04 * b, 0.05 * (c + 0.5)] for b in g for c in g])
    return np.vstack([top, side])


def _session(arm, hand, keys, clock: FakeClock) -> FreedriveSession:  # type: ignore[no-untyped-def]
    cloud = _object_cloud()
    return FreedriveSession(
        arm,
        hand,
        keys,
        "jelly_box",
        "cuboid",
        object_frame(cloud),
        cloud,
        FreedriveSettings(rate_hz=RATE_HZ, operator="ada"),
        clock=clock,
        sleep=clock.sleep,
    )


def test_a_freedrive_demonstration_is_the_operators_path_closed_where_they_pressed_c(
    bench, bus, tmp_path
) -> None:  # type: ignore[no-untyped-def]
    arm, hand, robot, clock = bench
    session = _session(arm, hand, _keys(tmp_path, (2.5, "c"), (4.0, "y")), clock)
    T_at_c = arm.kin.fk(robot.hand_q(2.5))
    episode = session.run(tmp_path / "out")
    assert episode is not None and episode.held and episode.source == "freedrive" and episode.user == "ada"
    # teach mode from the start; held still while the hand closed; free again to carry; ended
    names = [n for n, _ in robot.calls if n != "setTcp"]
    assert names == ["teachMode", "endTeachMode", "teachMode", "endTeachMode"]
    assert robot.calls[2][1] == pytest.approx(2.5, abs=1.5 / RATE_HZ)
    assert not robot.teaching
    # the hand really closed: the finger tendon and the scoop motors were sent their goals
    assert bus.motors[3].get("goal", 4) != ZERO[3] and bus.motors[4].get("goal", 4) != ZERO[4]
    # frames at the recording rate, along the operator's path; the pre-grasp where c came
    assert np.median(np.diff(episode.timestamps_s)) == pytest.approx(1.0 / RATE_HZ, rel=1e-6)
    assert episode.timestamps_s[-1] == pytest.approx(4.0, abs=2.0 / RATE_HZ)
    k = episode.pregrasp_frame
    assert episode.timestamps_s[k] == pytest.approx(2.5, abs=1.5 / RATE_HZ)
    np.testing.assert_allclose(episode.state[k, :3], T_at_c[:3, 3], atol=1e-6)
    T_wh = episode.tcp_poses()[k]
    p = pregrasp_vector(np.linalg.inv(episode.T_world_object) @ T_wh, tuple(episode.state[k, 7:9]))
    np.testing.assert_allclose(episode.pregrasp, p, atol=1e-9)
    assert episode.state[-1, 9] > 0.5  # the fingers flexed by the end (mean flexion, rad)
    # the dataset reads it back: the same row
    write_dataset(tmp_path / "ds", [episode], RATE_HZ, {"synthetic": False})
    (back,) = read_dataset(tmp_path / "ds")
    assert (back.object, back.source, back.held, back.pregrasp_frame) == ("jelly_box", "freedrive", True, k)
    np.testing.assert_allclose(back.pregrasp, episode.pregrasp, atol=1e-5)
    np.testing.assert_allclose(back.state, episode.state, atol=1e-5)


def test_a_vanished_arm_ends_teach_mode_and_keeps_the_frames(bench, tmp_path) -> None:  # type: ignore[no-untyped-def]
    arm, hand, robot, clock = bench
    robot.vanish_at_s = 1.0
    session = _session(arm, hand, _keys(tmp_path, (2.5, "c"), (4.0, "y")), clock)
    with pytest.raises(FreedriveAborted, match="connection lost") as info:
        session.run(tmp_path / "out")
    assert robot.calls[-1][0] == "endTeachMode" and not robot.teaching
    with np.load(info.value.frames_path) as saved:
        assert saved["timestamps_s"][-1] == pytest.approx(1.0, abs=2.0 / RATE_HZ)
        assert len(saved["state"]) == len(saved["timestamps_s"]) > 10
        assert int(saved["pregrasp_frame"]) == -1


def test_giving_up_before_closing_writes_nothing_and_frees_nothing(bench, tmp_path) -> None:  # type: ignore[no-untyped-def]
    arm, hand, robot, clock = bench
    session = _session(arm, hand, _keys(tmp_path, (0.5, "y"), (1.0, "q")), clock)
    assert session.run(tmp_path / "out") is None  # y before c means nothing
    assert [n for n, _ in robot.calls if n != "setTcp"] == ["teachMode", "endTeachMode"]
    assert [r["key"] for r in session.log] == ["y", "q"]


def test_terminal_keys_come_one_at_a_time_without_enter() -> None:
    """Typed on a real pseudo-terminal after the reader has put it in cbreak mode: each key
    arrives alone, lower-cased; the terminal's mode is back when the reading ends."""
    import termios

    master, slave = os.openpty()
    try:
        saved = termios.tcgetattr(slave)
        with os.fdopen(os.dup(slave), "r") as stream:
            presses = TerminalKeys(stream).presses()
            threading.Timer(0.2, lambda: os.write(master, b"cY")).start()
            assert [next(presses)[1], next(presses)[1]] == ["c", "y"]
            presses.close()
        assert termios.tcgetattr(slave)[3] == saved[3]  # the local modes, echo and canonical
        # a reader blocked on its own thread (as the recorder's is): close() restores the mode
        with os.fdopen(os.dup(slave), "r") as stream:
            keys = TerminalKeys(stream)
            reader = threading.Thread(target=lambda: next(keys.presses(), None), daemon=True)
            reader.start()
            deadline = time.monotonic() + 2.0
            while termios.tcgetattr(slave)[3] == saved[3] and time.monotonic() < deadline:
                time.sleep(0.01)
            assert termios.tcgetattr(slave)[3] != saved[3]  # in cbreak mode while it reads
            keys.close()
            assert termios.tcgetattr(slave)[3] == saved[3]
            os.write(master, b"q\n")  # let the reader go
            reader.join(2.0)
    finally:
        os.close(master)
        os.close(slave)


def test_freedrive_on_a_simulated_bench_file_says_what_it_needs(tmp_path, capsys) -> None:  # type: ignore[no-untyped-def]
    sim_bench = ROOT / "config" / "cells" / "ssg_ur5_primitives.yaml"
    rc = main(
        [
            "demos",
            "record",
            "--freedrive",
            "--cell",
            str(sim_bench),
            "--object",
            "cube",
            "--out",
            str(tmp_path),
        ]
    )
    assert rc == 2
    assert "ur_rtde" in capsys.readouterr().err
    bad = tmp_path / "keys.jsonl"
    bad.write_text('{"t_s": 0.1, "key": "w"}\n', encoding="utf-8")
    rc = main(["demos", "record", "--freedrive", "--cell", str(CELL), "--object", "cube", "--keys", str(bad)])
    assert rc == 2
    assert "unknown key 'w'" in capsys.readouterr().err


class CameraDriver:
    """The simulated bench's depth camera with a driver's lifecycle (connect, disconnect)."""

    def __init__(self, camera) -> None:  # type: ignore[no-untyped-def]
        self.camera = camera

    def connect(self) -> None:
        pass

    def disconnect(self) -> None:
        pass

    def read_rgbd(self):  # type: ignore[no-untyped-def]
        return self.camera.read_rgbd()


def test_sessions_add_to_one_dataset_and_another_rate_is_refused(bus, tmp_path) -> None:  # type: ignore[no-untyped-def]
    """Two sessions to one ``--out`` make a dataset of two episodes, the keys of each kept
    beside it; a third at another rate is refused before any device is touched."""
    from scoopcell.app.cli.primitives_freedrive import record_freedrive
    from scoopcell.app.config.objects import load_object_set
    from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell

    sim_cell = load_ssg_cell(ROOT / "config" / "cells" / "ssg_ur5_primitives.yaml")
    sim = build_ssg_sim_cell(sim_cell, seed=3)
    try:
        cube = load_object_set(ROOT / "config" / "objects" / "primitives_train.yaml")["jelly_box"]
        sim.world.place_object(cube, sim_cell.object_area_xy_m, 0.3, 0.5)
        sim.world.step(120)
        out = tmp_path / "demos"
        keys = tmp_path / "keys.jsonl"
        keys.write_text('{"t_s": 0.1, "key": "c"}\n{"t_s": 0.3, "key": "y"}\n', encoding="utf-8")
        for n in (1, 2):
            arm, hand, _, _ = _devices(bus)
            summary = record_freedrive(
                load_ssg_cell(CELL), "jelly_box", "cuboid", out, keys,
                FreedriveSettings(rate_hz=RATE_HZ), arm, hand, CameraDriver(sim.camera),
            )  # fmt: skip
            assert summary["episodes"] == n and summary["held"]
        episodes = read_dataset(out)
        assert [e.source for e in episodes] == ["freedrive", "freedrive"]
        assert all(abs(e.lwh_m[1] - 0.085) < 0.01 for e in episodes)  # the jelly box, as the camera saw it
        assert (out / "input_episode_000000.jsonl").is_file() and (
            out / "input_episode_000001.jsonl"
        ).is_file()
        arm, hand, robot, _ = _devices(bus)
        with pytest.raises(ValueError, match=f"at {RATE_HZ} Hz"):
            record_freedrive(
                load_ssg_cell(CELL), "jelly_box", "cuboid", out, keys,
                FreedriveSettings(rate_hz=125), arm, hand, CameraDriver(sim.camera),
            )  # fmt: skip
        assert robot.calls == [] and len(read_dataset(out)) == 2
    finally:
        sim.close()
