"""The ``devices:`` section of a cell file: which real driver serves each device, and its settings."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import BaseModel, ConfigDict, Field

from scoopcell.devices.ati_netft import NetFtConfig
from scoopcell.devices.dynamixel.dsg_gripper import DynamixelGripperConfig
from scoopcell.devices.dynamixel.ssg_hand import DynamixelScoopHandConfig
from scoopcell.devices.esp32_camera import Esp32CameraConfig
from scoopcell.devices.kuka.sunrise_arm import SunriseConfig
from scoopcell.devices.realsense_camera import RealSenseConfig
from scoopcell.devices.ur.rtde_arm import URConfig


class URArmDevice(URConfig):
    backend: Literal["ur_rtde"]


class SunriseArmDevice(SunriseConfig):
    backend: Literal["sunrise"]


class DynamixelGripperDevice(DynamixelGripperConfig):
    backend: Literal["dynamixel"]


class DynamixelScoopHandDevice(DynamixelScoopHandConfig):
    backend: Literal["dynamixel"]


class Esp32CameraDevice(Esp32CameraConfig):
    backend: Literal["esp32"]


class RealSenseCameraDevice(RealSenseConfig):
    backend: Literal["realsense"]


class NetFtDevice(NetFtConfig):
    backend: Literal["ati_netft"]


class URTcpForceDevice(BaseModel):
    """The UR's own TCP force/torque (from its joint currents or e-Series wrist sensor)."""

    model_config = ConfigDict(extra="forbid", frozen=True)
    backend: Literal["ur_tcp"]
    host: str


class DevicesConfig(BaseModel):
    """The real drivers of a cell, per device: the tray cell's gripper (the DSG) and palm
    camera (ESP32), the SSG bench's hand and RGB-D camera (RealSense)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    arm: Annotated[URArmDevice | SunriseArmDevice, Field(discriminator="backend")] | None = None
    gripper: DynamixelGripperDevice | None = None
    hand: DynamixelScoopHandDevice | None = None
    camera: Annotated[Esp32CameraDevice | RealSenseCameraDevice, Field(discriminator="backend")] | None = None
    ft: Annotated[NetFtDevice | URTcpForceDevice, Field(discriminator="backend")] | None = None
