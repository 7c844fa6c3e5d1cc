"""A set of Dynamixel position servos on one bus: set-up, goals with a PWM (effort) limit,
waiting until they reach their goals or stall on a load, reboot after a hardware error,
health and stop. The grippers' drivers map their joints onto these motors."""

from __future__ import annotations

import time
from collections.abc import Callable, Iterable
from typing import Annotated, Self

from pydantic import BaseModel, ConfigDict, Field

from scoopcell.devices.dynamixel.bus import BusConfig, DynamixelBus, MotorHardwareError
from scoopcell.devices.dynamixel.control_table import Register, describe_hardware_error
from scoopcell.devices.errors import DeviceError


class DynamixelBusSettings(BaseModel):
    """The bus and wait settings every Dynamixel device's config shares (from the cell file)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    port: str
    baud_rate: int = 57600
    protocol: float = 2.0
    registers: dict[str, tuple[int, int]] = {}
    reboot_on_error: bool = True
    wait_timeout_s: Annotated[float, Field(gt=0.0, le=30.0)] = 3.0
    position_tolerance_ticks: Annotated[int, Field(ge=1, le=200)] = 15


class DynamixelDevice:
    """The connection lifecycle of a device built on ``self.motors`` (a ``DynamixelMotors``)."""

    motors: DynamixelMotors

    def connect(self) -> None:
        """Open the bus, check every motor answers and is the expected model, set it up."""
        self.motors.connect()

    def disconnect(self) -> None:
        """Close the bus (the motors keep their last goals)."""
        self.motors.close()

    def __enter__(self) -> Self:
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.disconnect()


class DynamixelMotors:
    """Motors ``ids`` on ``bus`` (Protocol 2.0), all in position mode with a profile velocity."""

    def __init__(
        self,
        bus: DynamixelBus,
        ids: Iterable[int],
        model_number: int,
        model_name: str,
        profile_velocity: int,
        pwm_limit: int,
        reboot_on_error: bool = True,
        wait_timeout_s: float = 3.0,
        position_tolerance_ticks: int = 15,
        stall_s: float = 0.2,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.bus = bus
        self.ids = list(ids)
        self.model_number, self.model_name = model_number, model_name
        self.profile_velocity, self.pwm_limit = profile_velocity, pwm_limit
        self.reboot_on_error = reboot_on_error
        self.wait_timeout_s, self.tolerance = wait_timeout_s, position_tolerance_ticks
        self.stall_s = stall_s  # no tick of motion this long, short of the goal: held by a load
        self._clock = clock
        self.goal: dict[int, int] = {}

    @classmethod
    def from_settings(
        cls,
        settings: DynamixelBusSettings,
        ids: Iterable[int],
        model_number: int,
        model_name: str,
        profile_velocity: int,
        pwm_limit: int,
        clock: Callable[[], float] = time.monotonic,
    ) -> DynamixelMotors:
        """The motors ``ids`` on the bus ``settings`` names (register addresses overridden by
        name)."""
        overrides = {Register[name]: (int(v[0]), int(v[1])) for name, v in settings.registers.items()}
        bus = DynamixelBus(BusConfig(settings.port, settings.baud_rate, settings.protocol), overrides)
        return cls(
            bus,
            ids,
            model_number,
            model_name,
            profile_velocity,
            pwm_limit,
            reboot_on_error=settings.reboot_on_error,
            wait_timeout_s=settings.wait_timeout_s,
            position_tolerance_ticks=settings.position_tolerance_ticks,
            clock=clock,
        )

    def connect(self) -> None:
        """Open the bus, check every motor answers and is the expected model, set it up."""
        self.bus.open()
        for i in self.ids:
            model = self.bus.ping(i)
            if model != self.model_number:
                raise DeviceError(
                    f"motor {i} is model {model}, expected {self.model_name} ({self.model_number})"
                )
            self.init_motor(i)

    def init_motor(self, motor_id: int) -> None:
        """Position mode, profile velocity, full PWM, torque on."""
        self.bus.write(motor_id, Register.TORQUE_ENABLE, 0)
        self.bus.write(motor_id, Register.OPERATING_MODE, 3)
        self.bus.write(motor_id, Register.PROFILE_VELOCITY, self.profile_velocity)
        self.bus.write(motor_id, Register.GOAL_PWM, self.pwm_limit)
        self.bus.write(motor_id, Register.TORQUE_ENABLE, 1)

    def close(self) -> None:
        """Close the bus (the motors keep their last goals)."""
        self.bus.close()

    def recover(self, e: MotorHardwareError) -> None:
        """Reboot a motor that reported a hardware error and set it up again (if configured)."""
        if self.reboot_on_error:
            self.bus.reboot(e.motor_id)
            time.sleep(0.05)
            self.init_motor(e.motor_id)

    def command(self, goals: dict[int, int], effort: float = 1.0) -> None:
        """Goal positions (ticks) with the PWM limited to ``effort`` of full scale."""
        pwm = max(1, round(effort * self.pwm_limit))
        try:
            for i, goal in goals.items():
                self.bus.write(i, Register.GOAL_PWM, pwm)
                self.bus.write(i, Register.GOAL_POSITION, goal)
                self.goal[i] = goal
        except MotorHardwareError as e:
            self.recover(e)
            raise

    def wait(self, ids: Iterable[int] | None = None, what: str = "motors") -> None:
        """Until the motors are at their goals or have stopped moving (held back by a load)."""
        ids = list(ids or self.goal)
        deadline = self._clock() + self.wait_timeout_s
        since: dict[int, int] = {}  # the positions when it was last seen moving
        moved_at = self._clock()
        while self._clock() < deadline:
            pos = self.positions(ids)
            if all(abs(pos[i] - self.goal[i]) <= self.tolerance for i in ids):
                return
            short = [i for i in ids if abs(pos[i] - self.goal[i]) > self.tolerance]
            # Moving: the motor says so (its Moving flag), or its position changed since it was
            # last seen moving — not only since the last poll: a loaded machine can poll faster
            # than a slow motor ticks, one tick a poll.
            if not since or any(abs(pos[i] - since[i]) > 1 for i in ids) or self._moving(short):
                moved_at = self._clock()
                since = pos
            elif self._clock() - moved_at >= self.stall_s:
                return  # stalled on what the hand holds: the effort limit holds it
            time.sleep(0.01)
        raise DeviceError(f"{what} did not settle within {self.wait_timeout_s:.1f} s")

    def _moving(self, ids: Iterable[int]) -> bool:
        """Whether any of the motors reports itself moving (the Moving register)."""
        try:
            return any(self.bus.read(i, Register.MOVING) for i in ids)
        except MotorHardwareError as e:
            self.recover(e)
            raise

    def positions(self, ids: Iterable[int] | None = None) -> dict[int, int]:
        """Present positions (ticks)."""
        try:
            return {i: self.bus.read(i, Register.PRESENT_POSITION) for i in (ids or self.ids)}
        except MotorHardwareError as e:
            self.recover(e)
            raise

    def status(self) -> list[dict[str, int]]:
        """Per motor: ID, temperature (°C) and hardware error status byte (0 = healthy)."""
        return [
            {
                "id": i,
                "temperature_c": self.bus.read(i, Register.PRESENT_TEMPERATURE, check_alert=False),
                "hardware_error": self.bus.read(i, Register.HARDWARE_ERROR_STATUS, check_alert=False),
            }
            for i in self.ids
        ]

    def health(self) -> str | None:
        """None when every motor answers with a clear hardware error status; otherwise which
        motor reports what (overload, overheating, ...); a silent one raises DeviceLost."""
        bad = [
            f"motor {m['id']} reports hardware error {describe_hardware_error(m['hardware_error'])}"
            for m in self.status()
            if m["hardware_error"]
        ]
        return "; ".join(bad) or None

    def hold(self) -> None:
        """Every motor's goal set to where it is."""
        for i in self.ids:
            here = self.bus.read(i, Register.PRESENT_POSITION)
            self.bus.write(i, Register.GOAL_POSITION, here)
            self.goal[i] = here
