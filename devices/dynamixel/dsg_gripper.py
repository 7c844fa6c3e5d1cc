"""The Double-Scoop Gripper on two Dynamixel MX-28 tendon motors, as a Gripper backend.

The gripper interface maps onto motor positions with a per-motor calibration from config: the
goal position (ticks) when the scoops are closed, and when the fingers are opened by the
gripper spec's ``max_open_rad``; finger angles in between are linear in ticks. ``close`` limits
the effort with the motors' goal PWM. A motor that reports a hardware error is rebooted (when
configured) and the command fails with the error named.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

from scoopcell.devices.command_checks import check_effort, check_opening
from scoopcell.devices.dynamixel.bus import MotorHardwareError
from scoopcell.devices.dynamixel.control_table import (
    LOAD_UNIT,
    MX28_MODEL_NUMBER,
    PWM_LIMIT,
    TICKS_PER_REV,
    Register,
)
from scoopcell.devices.dynamixel.motors import DynamixelBusSettings, DynamixelDevice, DynamixelMotors
from scoopcell.devices.interfaces import GripperState
from scoopcell.planners.grippers.dsg import DoubleScoopGripperSpec


class MotorCalibration(BaseModel):
    """One tendon motor: its bus ID and its goal positions (ticks) closed and fully open."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    id: Annotated[int, Field(ge=0, le=252)]
    closed_ticks: Annotated[int, Field(ge=0, le=4095)]
    open_ticks: Annotated[int, Field(ge=0, le=4095)]


class DynamixelGripperConfig(DynamixelBusSettings):
    """The gripper's motors on their bus, from the cell config."""

    motors: Annotated[list[MotorCalibration], Field(min_length=1, max_length=4)]
    profile_velocity: Annotated[int, Field(ge=0, le=1023)] = 200  # 0.229 rev/min units; 0 = maximum


class DynamixelScoopGripper(DynamixelDevice):
    """Gripper backend for the DSG's two MX-28 motors (Protocol 2.0, dynamixel-sdk)."""

    def __init__(
        self,
        config: DynamixelGripperConfig,
        spec: DoubleScoopGripperSpec,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.config, self.spec, self._clock = config, spec, clock
        self.motors = DynamixelMotors.from_settings(
            config,
            [m.id for m in config.motors],
            MX28_MODEL_NUMBER,
            "an MX-28",
            config.profile_velocity,
            PWM_LIMIT,
            clock,
        )
        self.bus = self.motors.bus

    # -- mapping ------------------------------------------------------------------------
    def _ticks_for_angle(self, m: MotorCalibration, angle_rad: float) -> int:
        frac = min(max(angle_rad / self.spec.max_open_rad, 0.0), 1.0)
        return round(m.closed_ticks + frac * (m.open_ticks - m.closed_ticks))

    def _angle_for_ticks(self, m: MotorCalibration, ticks: int) -> float:
        span = m.open_ticks - m.closed_ticks
        return self.spec.max_open_rad * (ticks - m.closed_ticks) / span if span else 0.0

    def _command(self, angle_rad: float, effort: float) -> None:
        self.motors.command({m.id: self._ticks_for_angle(m, angle_rad) for m in self.config.motors}, effort)

    # -- the Gripper interface ------------------------------------------------------------
    def open(self, opening_m: float, wait: bool = True) -> GripperState:
        """Open so the scoop tips are ``opening_m`` apart (clipped to the mechanical range)."""
        check_opening(opening_m)
        self._command(self.spec.open_angle_for_width(opening_m), 1.0)
        if wait:
            self.motors.wait(what="gripper")
        return self.state()

    def close(self, effort: float = 1.0, wait: bool = True) -> GripperState:
        """Close with the motors' PWM limited to ``effort`` of full scale."""
        check_effort(effort)
        self._command(0.0, effort)
        if wait:
            self.motors.wait(what="gripper")
        return self.state()

    def state(self) -> GripperState:
        """Present positions (rad at the horn from closed), loads, tip opening and motion."""
        pos, load, moving, angles = [], [], False, []
        try:
            for m in self.config.motors:
                t = self.bus.read(m.id, Register.PRESENT_POSITION)
                pos.append((t - m.closed_ticks) * 2 * math.pi / TICKS_PER_REV)
                load.append(self.bus.read_signed(m.id, Register.PRESENT_LOAD) * LOAD_UNIT)
                moving = moving or bool(self.bus.read(m.id, Register.MOVING))
                angles.append(self._angle_for_ticks(m, t))
        except MotorHardwareError as e:
            self.motors.recover(e)
            raise
        opening = 2.0 * sum(self.spec.tip_half_opening_m(max(a, 0.0)) for a in angles) / len(angles)
        return GripperState(tuple(pos), tuple(load), opening, moving, self._clock())

    def motor_status(self) -> list[dict[str, int]]:
        """Per motor: ID, temperature (°C) and hardware error status byte (0 = healthy)."""
        return self.motors.status()

    def health(self) -> str | None:
        """None when every motor answers with a clear hardware error status; otherwise which
        motor reports what (overload, overheating, ...), or which one is silent."""
        return self.motors.health()

    def stop(self) -> None:
        """Hold every motor where it is."""
        self.motors.hold()
