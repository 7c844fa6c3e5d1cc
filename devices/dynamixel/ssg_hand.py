"""The Soft ScoopGripper on four Dynamixel motors (Protocol 2.0, dynamixel-sdk), as a
``ScoopHand`` backend: the right and left dovetails, the finger tendon (both fingers, one
differential) and the scoop tendon.

Each motor has a calibration from config: the goal position (ticks) at the joint's zero and
the ticks per radian at the joint (signed: the direction and the tendon or gear ratio).
Dovetails are positioned; the tendons are driven toward full flexion / full closing with the
goal PWM as the effort limit, so they stop where the fingers or the scoop meet the object.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from typing import Annotated

from pydantic import BaseModel, ConfigDict, Field

from scoopcell.devices.command_checks import check_dovetails, check_effort
from scoopcell.devices.dynamixel.bus import MotorHardwareError
from scoopcell.devices.dynamixel.control_table import LOAD_UNIT, Register
from scoopcell.devices.dynamixel.motors import DynamixelBusSettings, DynamixelDevice, DynamixelMotors
from scoopcell.devices.interfaces import ScoopHandState
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec

XM430_MODEL_NUMBER = 1020  # XM430-W350 (the SSG's motors); an MX-28 (2.0 firmware) is 30
XM430_PWM_LIMIT = 885


class JointMotor(BaseModel):
    """One motor: bus ID, goal position at the joint's zero, ticks per joint radian (signed)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    id: Annotated[int, Field(ge=0, le=252)]
    zero_ticks: Annotated[int, Field(ge=0, le=4095)]
    ticks_per_rad: float = Field(default=4096 / (2 * math.pi))

    def ticks(self, angle_rad: float) -> int:
        return round(self.zero_ticks + angle_rad * self.ticks_per_rad)

    def angle(self, ticks: int) -> float:
        return (ticks - self.zero_ticks) / self.ticks_per_rad if self.ticks_per_rad else 0.0


class DynamixelScoopHandConfig(DynamixelBusSettings):
    """The hand's four motors on their bus, from the bench config."""

    model_number: int = XM430_MODEL_NUMBER
    pwm_limit: Annotated[int, Field(ge=1, le=2000)] = XM430_PWM_LIMIT
    dovetail_r: JointMotor
    dovetail_l: JointMotor
    fingers: JointMotor  # the finger tendon; its angle is the fingers' mean flexion
    scoop: JointMotor  # the scoop tendon; its angle is the scoop hinge's
    profile_velocity: Annotated[int, Field(ge=0, le=1023)] = 100


class DynamixelScoopHand(DynamixelDevice):
    """ScoopHand backend for the SSG's four motors."""

    def __init__(
        self,
        config: DynamixelScoopHandConfig,
        spec: SoftScoopGripperSpec,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.config, self.spec, self._clock = config, spec, clock
        self._joints = [config.dovetail_r, config.dovetail_l, config.fingers, config.scoop]
        model_name = "an XM430-W350" if config.model_number == XM430_MODEL_NUMBER else "the configured model"
        self.motors = DynamixelMotors.from_settings(
            config,
            [j.id for j in self._joints],
            config.model_number,
            model_name,
            config.profile_velocity,
            config.pwm_limit,
            clock,
        )

    def _move(self, goals: dict[JointMotor, float], effort: float, wait: bool, what: str) -> ScoopHandState:
        self.motors.command({j.id: j.ticks(a) for j, a in goals.items()}, effort)
        if wait:
            self.motors.wait([j.id for j in goals], what=what)
        return self.state()

    # -- the ScoopHand interface ----------------------------------------------------------
    def set_dovetails(self, theta_r_rad: float, theta_l_rad: float, wait: bool = True) -> ScoopHandState:
        """Turn the fingers' flexion planes to θR, θL (rad, within ±max_dovetail_rad)."""
        check_dovetails(theta_r_rad, theta_l_rad, self.spec.max_dovetail_rad)
        c = self.config
        return self._move({c.dovetail_r: theta_r_rad, c.dovetail_l: theta_l_rad}, 1.0, wait, "dovetails")

    def flex_fingers(self, effort: float = 1.0, wait: bool = True) -> ScoopHandState:
        """Reel in the finger tendon toward full flexion, the PWM limited to ``effort``."""
        check_effort(effort)
        return self._move({self.config.fingers: self.spec.max_flex_rad}, effort, wait, "fingers")

    def extend_fingers(self, wait: bool = True) -> ScoopHandState:
        """Pay out the finger tendon: the elastic joints straighten the fingers."""
        return self._move({self.config.fingers: 0.0}, 1.0, wait, "fingers")

    def close_scoop(self, effort: float = 1.0, wait: bool = True) -> ScoopHandState:
        """Reel in the scoop tendon toward fully closed, the PWM limited to ``effort``."""
        check_effort(effort)
        return self._move({self.config.scoop: self.spec.scoop_max_close_rad}, effort, wait, "scoop")

    def open_scoop(self, wait: bool = True) -> ScoopHandState:
        """Pay out the scoop tendon: the hinge lays the scoop flat."""
        return self._move({self.config.scoop: 0.0}, 1.0, wait, "scoop")

    def state(self) -> ScoopHandState:
        """The four joints' angles (rad) and the motors' loads (fraction of full torque)."""
        angles, loads, moving = [], [], False
        bus = self.motors.bus
        try:
            for j in self._joints:
                angles.append(j.angle(bus.read(j.id, Register.PRESENT_POSITION)))
                loads.append(bus.read_signed(j.id, Register.PRESENT_LOAD) * LOAD_UNIT)
                moving = moving or bool(bus.read(j.id, Register.MOVING))
        except MotorHardwareError as e:
            self.motors.recover(e)
            raise
        return ScoopHandState(
            dovetail_rad=(angles[0], angles[1]),
            flex_rad=(angles[2], angles[2]),  # one tendon, one differential: both fingers
            scoop_rad=angles[3],
            load=(loads[0], loads[1], loads[2], loads[3]),
            moving=moving,
            stamp_s=self._clock(),
        )

    def health(self) -> str | None:
        """None when all four motors report no hardware error; otherwise which and what."""
        return self.motors.health()

    def stop(self) -> None:
        """Hold every motor where it is."""
        self.motors.hold()
