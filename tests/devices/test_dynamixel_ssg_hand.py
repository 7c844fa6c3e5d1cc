"""The Soft ScoopGripper's four-motor Dynamixel driver against the Protocol 2.0 bus emulator
on a pseudo-terminal: calibrated goals, effort-limited tendons stalling on an object, refused
commands, a wrong motor model, and health."""

from __future__ import annotations

import math
from collections.abc import Iterator

import pytest

from scoopcell.devices.dynamixel.ssg_hand import (
    XM430_MODEL_NUMBER,
    DynamixelScoopHand,
    DynamixelScoopHandConfig,
    JointMotor,
)
from scoopcell.devices.errors import DeviceError, MotionRejected
from scoopcell.devices.interfaces import ScoopHand
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
from tests.peers.dxl_bus_emulator import DynamixelBusEmulator, EmulatedMotor

PER_RAD = 4096 / (2 * math.pi)
ZERO = {1: 2048, 2: 2048, 3: 3000, 4: 3000}


@pytest.fixture()
def bus() -> Iterator[DynamixelBusEmulator]:
    emu = DynamixelBusEmulator(
        [EmulatedMotor(i, position=ZERO[i], model=XM430_MODEL_NUMBER) for i in (1, 2, 3, 4)]
    )
    yield emu
    emu.close()


def _hand(emu: DynamixelBusEmulator, **kw) -> DynamixelScoopHand:  # type: ignore[no-untyped-def]
    cfg = DynamixelScoopHandConfig(
        port=emu.port,
        baud_rate=1_000_000,
        dovetail_r=JointMotor(id=1, zero_ticks=ZERO[1], ticks_per_rad=PER_RAD),
        dovetail_l=JointMotor(id=2, zero_ticks=ZERO[2], ticks_per_rad=-PER_RAD),  # mounted mirrored
        fingers=JointMotor(id=3, zero_ticks=ZERO[3], ticks_per_rad=-0.5 * PER_RAD),  # reels in downward
        scoop=JointMotor(id=4, zero_ticks=ZERO[4], ticks_per_rad=-PER_RAD),
        profile_velocity=0,
        **kw,
    )
    return DynamixelScoopHand(cfg, SoftScoopGripperSpec())


def test_the_dovetails_and_tendons_go_to_their_calibrated_goals(bus: DynamixelBusEmulator) -> None:
    with _hand(bus) as h:
        assert isinstance(h, ScoopHand)
        # a move returns once every motor is within the driver's position tolerance of its goal
        at_goal_rad = h.config.position_tolerance_ticks / PER_RAD + 1e-6
        s = h.set_dovetails(-0.5, 0.8)
        assert bus.motors[1].get("goal", 4) == round(2048 - 0.5 * PER_RAD)
        assert bus.motors[2].get("goal", 4) == round(2048 - 0.8 * PER_RAD)
        assert s.dovetail_rad == pytest.approx((-0.5, 0.8), abs=at_goal_rad)
        s = h.close_scoop(1.0)
        assert s.scoop_rad == pytest.approx(SoftScoopGripperSpec().scoop_max_close_rad, abs=at_goal_rad)
        s = h.open_scoop()
        assert abs(s.scoop_rad) < at_goal_rad


def test_the_finger_tendon_stalls_on_an_object_at_its_effort_limit(bus: DynamixelBusEmulator) -> None:
    with _hand(bus) as h:
        bus.motors[3].obstacle_ticks = 2700  # the fingers meet the object 300 ticks in
        s = h.flex_fingers(0.4)
        assert bus.motors[3].get("pwm", 2) == round(0.4 * 885)
        expected = (2700 - 3000) / (-0.5 * PER_RAD)
        assert s.flex_rad == pytest.approx((expected, expected), abs=0.01)
        assert s.flex_rad[0] < SoftScoopGripperSpec().max_flex_rad - 0.3  # held back, not at the stop
        assert abs(s.load[2]) == pytest.approx(0.4, abs=0.01)  # pressing at its PWM limit
        bus.motors[3].obstacle_ticks = None
        # Straight again, to the driver's own at-goal tolerance (15 ticks, 0.046 rad on this
        # tendon): wait() returns once within it, and a loaded machine polls it 5 ticks short.
        at_goal_rad = h.config.position_tolerance_ticks / (0.5 * PER_RAD) + 1e-6
        assert max(h.extend_fingers().flex_rad) <= at_goal_rad


def test_bad_commands_are_refused_before_anything_moves(bus: DynamixelBusEmulator) -> None:
    with _hand(bus) as h:
        with pytest.raises(MotionRejected, match="theta_r_rad"):
            h.set_dovetails(3.0, 0.0)
        with pytest.raises(ValueError, match="effort"):
            h.flex_fingers(1.5)
        assert bus.motors[1].get("goal", 4) == ZERO[1] and bus.motors[3].get("goal", 4) == ZERO[3]


def test_a_wrong_motor_model_and_a_motor_error_are_named(bus: DynamixelBusEmulator) -> None:
    with pytest.raises(DeviceError, match="motor 1 is model 1020, expected the configured model \\(30\\)"):
        _hand(bus, model_number=30).connect()
    with _hand(bus, reboot_on_error=False) as h:
        assert h.health() is None
        bus.motors[4].put("hw_error", 1, 1 << 5)
        assert h.health() == "motor 4 reports hardware error overload"
