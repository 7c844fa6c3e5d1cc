"""The MX-28 (Protocol 2.0 firmware) control table as data: register → (address, size in bytes).

From ROBOTIS' MX-28(2.0) e-manual. A cell file may override addresses (``registers:``) for a
model whose table differs; the driver never spells an address itself.
"""

from __future__ import annotations

from enum import Enum


class Register(Enum):
    """Registers the gripper driver uses, with their MX-28(2.0) (address, size)."""

    MODEL_NUMBER = (0, 2)
    ID = (7, 1)
    OPERATING_MODE = (11, 1)
    TORQUE_ENABLE = (64, 1)
    HARDWARE_ERROR_STATUS = (70, 1)
    GOAL_PWM = (100, 2)
    PROFILE_ACCELERATION = (108, 4)
    PROFILE_VELOCITY = (112, 4)
    GOAL_POSITION = (116, 4)
    MOVING = (122, 1)
    PRESENT_LOAD = (126, 2)
    PRESENT_VELOCITY = (128, 4)
    PRESENT_POSITION = (132, 4)
    PRESENT_TEMPERATURE = (146, 1)

    @property
    def address(self) -> int:
        return self.value[0]

    @property
    def size(self) -> int:
        return self.value[1]


MX28_MODEL_NUMBER = 30
TICKS_PER_REV = 4096
PROFILE_VELOCITY_UNIT_RPM = 0.229
PWM_LIMIT = 885  # the MX-28's full-scale PWM (100 %)
LOAD_UNIT = 0.001  # present load is in 0.1 % of the maximum torque

HARDWARE_ERROR_BITS = {
    0: "input voltage error",
    2: "overheating",
    3: "motor encoder error",
    4: "electrical shock",
    5: "overload",
}


def describe_hardware_error(status: int) -> str:
    """Human-readable text of a hardware error status byte."""
    names = [text for bit, text in HARDWARE_ERROR_BITS.items() if status & (1 << bit)]
    return ", ".join(names) if names else f"unknown hardware error 0x{status:02x}"
