"""The Dynamixel DSG driver (dynamixel-sdk) against a Protocol 2.0 bus emulator on a pty."""

from __future__ import annotations

from collections.abc import Iterator

import pytest

from scoopcell.devices.dynamixel.bus import MotorHardwareError
from scoopcell.devices.dynamixel.control_table import Register
from scoopcell.devices.dynamixel.dsg_gripper import (
    DynamixelGripperConfig,
    DynamixelScoopGripper,
    MotorCalibration,
)
from scoopcell.devices.errors import DeviceLost, MotionRejected
from scoopcell.planners.tray.cell_spec import CellSpec
from tests.peers.dxl_bus_emulator import (
    DynamixelBusEmulator,
    EmulatedMotor,
    crc16,
    status_packet,
    stuff,
    unstuff,
)

CLOSED, OPEN = 2048, 2048 + 700


@pytest.fixture()
def bus() -> Iterator[DynamixelBusEmulator]:
    emu = DynamixelBusEmulator([EmulatedMotor(1, position=CLOSED), EmulatedMotor(2, position=CLOSED)])
    yield emu
    emu.close()


def _gripper(emu: DynamixelBusEmulator, cell: CellSpec, **kw) -> DynamixelScoopGripper:
    cfg = DynamixelGripperConfig(
        port=emu.port,
        baud_rate=1_000_000,
        motors=[
            MotorCalibration(id=1, closed_ticks=CLOSED, open_ticks=OPEN),
            MotorCalibration(id=2, closed_ticks=CLOSED, open_ticks=OPEN),
        ],
        profile_velocity=0,
        **kw,
    )
    return DynamixelScoopGripper(cfg, cell.gripper)


def test_packet_framing_matches_the_protocol() -> None:
    # The ROBOTIS e-manual's ping status example: ID 1, model 0x0406, firmware 0x26.
    pkt = status_packet(1, 0, bytes([0x06, 0x04, 0x26]))
    assert pkt.hex() == "fffffd000107005500060426655d"
    # Our CRC agrees with the SDK's own table-driven one.
    from dynamixel_sdk import PacketHandler

    assert crc16(pkt[:-2]) == PacketHandler(2.0).updateCRC(0, list(pkt[:-2]), len(pkt) - 2)
    assert unstuff(stuff(b"\xff\xff\xfd\x01")) == b"\xff\xff\xfd\x01"


def test_open_and_close_move_the_motors_to_calibrated_goals(
    bus: DynamixelBusEmulator, cell: CellSpec
) -> None:
    with _gripper(bus, cell) as g:
        assert bus.motors[1].get("torque", 1) == 1  # torque enabled at connect
        s = g.open(0.08)
        assert s.opening_m == pytest.approx(0.08, abs=0.004)
        angle = cell.gripper.open_angle_for_width(0.08)
        expected = round(CLOSED + angle / cell.gripper.max_open_rad * (OPEN - CLOSED))
        assert abs(bus.motors[1].get("position", 4) - expected) <= 15
        assert abs(bus.motors[2].get("position", 4) - expected) <= 15
        s = g.close(0.4)
        assert s.opening_m < 0.01
        assert bus.motors[1].get("pwm", 2) == round(0.4 * 885)  # the effort limit reached the motor
        with pytest.raises(MotionRejected):
            g.close(0.0)
    assert bus.packets_seen > 20 and bus.crc_errors == 0


def test_close_on_an_item_stalls_and_reports_load(bus: DynamixelBusEmulator, cell: CellSpec) -> None:
    with _gripper(bus, cell) as g:
        g.open(0.10)
        for m in bus.motors.values():
            m.obstacle_ticks = CLOSED + 150  # the scoops close on an item
        s = g.close(0.5)
        assert s.opening_m > 0.02
        assert all(abs(load) >= 0.45 for load in s.motor_load)


def test_a_motor_that_stops_answering_raises_device_lost(bus: DynamixelBusEmulator, cell: CellSpec) -> None:
    with _gripper(bus, cell) as g:
        bus.motors[2].answering = False
        with pytest.raises(DeviceLost, match="motor 2"):
            g.state()


def test_overload_error_is_named_and_the_motor_rebooted(bus: DynamixelBusEmulator, cell: CellSpec) -> None:
    with _gripper(bus, cell, wait_timeout_s=2.0) as g:
        g.open(0.10)
        bus.motors[1].obstacle_ticks = CLOSED + 200
        bus.motors[1].overload_after_s = 0.1
        with pytest.raises(MotorHardwareError, match="motor 1: hardware error: overload"):
            g.close(1.0)
            g.state()
        # Rebooted and re-initialised: the error is cleared and torque is back on.
        assert g.motor_status()[0] == {"id": 1, "temperature_c": 31, "hardware_error": 0}
        assert bus.motors[1].get("hw_error", 1) == 0
        assert bus.motors[1].get("torque", 1) == 1
        bus.motors[1].obstacle_ticks = None
        bus.motors[1].overload_after_s = None
        assert g.close(1.0).opening_m < 0.01


def test_health_names_a_motor_reporting_a_hardware_error(bus: DynamixelBusEmulator, cell: CellSpec) -> None:
    with _gripper(bus, cell, reboot_on_error=False) as g:
        assert g.health() is None
        bus.motors[2].put("hw_error", 1, 1 << 5)  # the motor reports an overload while idle
        assert g.health() == "motor 2 reports hardware error overload"


def test_register_addresses_come_from_config(bus: DynamixelBusEmulator, cell: CellSpec) -> None:
    g = _gripper(bus, cell, registers={"PROFILE_VELOCITY": (112, 4)})
    assert g.bus._addr[Register.PROFILE_VELOCITY] == (112, 4)
