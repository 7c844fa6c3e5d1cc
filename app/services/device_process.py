"""``scoopcell device KIND``: one real driver as a zenoh node.

The backend is chosen by configuration through one registry of lazy factories (no if/elif in
behaviors, nothing imported until used).
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable
from typing import Any, Protocol

import zenoh

from scoopcell.app.config.devices import DevicesConfig
from scoopcell.devices.limited_arm import LimitedArm
from scoopcell.devices.limited_gripper import LimitedGripper, LimitedScoopHand
from scoopcell.devices.rpc_schema import DeviceKind
from scoopcell.devices.zenoh_config import ZenohSettings, make_zenoh_config
from scoopcell.devices.zenoh_node import DeviceNode
from scoopcell.planners.specs import SafetyLimits


class DriverCell(Protocol):
    """What a driver factory reads of a cell or bench file (the tray cell's ``CellFile`` and
    the SSG bench's ``SsgCellFile`` both are one)."""

    cell_id: str
    devices: DevicesConfig
    safety: SafetyLimits

    @property
    def zenoh(self) -> ZenohSettings: ...


def _ur_arm(cell: Any, cfg: Any) -> Any:
    from scoopcell.devices.ur.rtde_arm import URConfig, URRtdeArm
    from scoopcell.planners.trajectory import MotionLimits
    from scoopcell.sim_cell.tray.cell import make_kinematics

    kin = make_kinematics(cell)
    arm = URRtdeArm(
        URConfig(**cfg.model_dump(exclude={"backend"})),
        kin,
        MotionLimits.from_safety(cell.safety),
        cell.gripper.T_flange_tcp(),
    )
    return LimitedArm(arm, cell.safety, kin.fk)  # limits at the device, whoever calls it


def _sunrise_arm(cell: Any, cfg: Any) -> Any:
    from scoopcell.devices.kuka.sunrise_arm import SunriseConfig, SunriseIiwaArm
    from scoopcell.planners.trajectory import MotionLimits
    from scoopcell.sim_cell.tray.cell import make_kinematics

    kin = make_kinematics(cell)
    arm = SunriseIiwaArm(
        SunriseConfig(**cfg.model_dump(exclude={"backend"})), kin, MotionLimits.from_safety(cell.safety)
    )
    return LimitedArm(arm, cell.safety, kin.fk)  # limits at the device, whoever calls it


def _dxl_gripper(cell: Any, cfg: Any) -> Any:
    from scoopcell.devices.dynamixel.dsg_gripper import DynamixelGripperConfig, DynamixelScoopGripper

    gripper = DynamixelScoopGripper(
        DynamixelGripperConfig(**cfg.model_dump(exclude={"backend"})), cell.gripper
    )
    return LimitedGripper(gripper, cell.gripper.max_close_effort)  # limits at the device


def _dxl_hand(cell: Any, cfg: Any) -> Any:
    from scoopcell.devices.dynamixel.ssg_hand import DynamixelScoopHand, DynamixelScoopHandConfig

    hand = DynamixelScoopHand(DynamixelScoopHandConfig(**cfg.model_dump(exclude={"backend"})), cell.gripper)
    return LimitedScoopHand(hand, cell.gripper.max_effort)  # limits at the device


def _realsense(cell: Any, cfg: Any) -> Any:
    from scoopcell.devices.realsense_camera import RealSenseConfig, RealSenseDepthCamera

    return RealSenseDepthCamera(RealSenseConfig(**cfg.model_dump(exclude={"backend"})))


def _esp32(cell: Any, cfg: Any) -> Any:
    from scoopcell.devices.esp32_camera import Esp32Camera, Esp32CameraConfig

    return Esp32Camera(Esp32CameraConfig(**cfg.model_dump(exclude={"backend"})))


def _netft(cell: Any, cfg: Any) -> Any:
    from scoopcell.devices.ati_netft import AtiNetFt, NetFtConfig

    return AtiNetFt(NetFtConfig(**cfg.model_dump(exclude={"backend"})))


def _ur_tcp(cell: Any, cfg: Any) -> Any:
    from scoopcell.devices.ur.tcp_force import URTcpForce

    return URTcpForce(cfg.host)


Factory = Callable[[Any, Any], Any]
# (device name in the cell file, backend) → (the node's interface, the driver's factory).
BACKENDS: dict[tuple[str, str], tuple[DeviceKind, Factory]] = {
    ("arm", "ur_rtde"): ("arm", _ur_arm),
    ("arm", "sunrise"): ("arm", _sunrise_arm),
    ("gripper", "dynamixel"): ("gripper", _dxl_gripper),
    ("hand", "dynamixel"): ("scoop_hand", _dxl_hand),
    ("camera", "esp32"): ("camera", _esp32),
    ("camera", "realsense"): ("depth_camera", _realsense),
    ("ft", "ati_netft"): ("ft", _netft),
    ("ft", "ur_tcp"): ("ft", _ur_tcp),
}
DEVICE_NAMES: tuple[str, ...] = tuple(dict.fromkeys(name for name, _ in BACKENDS))


class NoSuchBackend(ValueError):
    """The cell file names no driver for that device, or one scoopcell does not have."""


def make_backend(cell: Any, kind: str, overrides: dict[str, Any]) -> tuple[DeviceKind, Any]:
    """The configured backend of device ``kind`` (its name in the cell file) with
    command-line ``overrides`` applied, and the interface its node serves."""
    cfg = getattr(cell.devices, kind)
    if overrides.get("backend") and (cfg is None or cfg.backend != overrides["backend"]):
        raise NoSuchBackend(
            f"the cell file configures no {overrides['backend']!r} {kind} (add it under devices.{kind})"
        )
    if cfg is None:
        raise NoSuchBackend(f"the cell file has no devices.{kind} section")
    patch = {k: v for k, v in overrides.items() if v is not None and k != "backend"}
    if patch:
        cfg = type(cfg).model_validate({**cfg.model_dump(), **patch})
    entry = BACKENDS.get((kind, cfg.backend))
    if entry is None:
        raise NoSuchBackend(
            f"no {cfg.backend!r} backend for a {kind} (known: {sorted(b for k, b in BACKENDS if k == kind)})"
        )
    interface, factory = entry
    return interface, factory(cell, cfg)


def _backend_name(backend: Any) -> str:
    """The driver's class, and whether the node's limits stand in front of it."""
    inner = getattr(backend, "inner", None)
    return f"{type(inner).__name__} behind the cell's limits" if inner is not None else type(backend).__name__


def run_device_process(
    cell: DriverCell,
    kind: str,
    overrides: dict[str, Any],
    listen: list[str] | None,
    say=print,
    zenoh_config: str | None = None,
    connect: list[str] | None = None,
) -> int:
    """Connect the driver, serve it on zenoh until SIGINT/SIGTERM, then disconnect
    (``zenoh_config``: a native zenoh config file merged under the cell's settings)."""
    if kind not in DEVICE_NAMES:
        raise NoSuchBackend(f"no device {kind!r} (known: {', '.join(DEVICE_NAMES)})")
    interface, backend = make_backend(cell, kind, overrides)
    z = cell.zenoh.with_endpoints(listen, connect, zenoh_config)
    backend.connect()
    with zenoh.open(make_zenoh_config(z)) as session:
        node = DeviceNode(
            session,
            cell.cell_id,
            kind,
            interface,
            backend,
            state_period_s=None if interface == "depth_camera" else z.state_period_s,  # frames on request
            frame_period_s=z.frame_period_s,
        )
        stop = threading.Event()
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda *_: stop.set())
        say(f"scoopcell device: {kind} ({_backend_name(backend)}) serving on cell {cell.cell_id!r}")
        try:
            stop.wait()
        finally:
            node.close()
            backend.disconnect()
        return 0
