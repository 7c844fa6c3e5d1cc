"""``scoopcell device KIND``: one real driver as a zenoh node.

The backend is chosen by configuration through one registry of lazy factories (no if/elif in
behaviors, nothing imported until used).
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable
from typing import Any, cast, get_args

import zenoh

from scoopcell.app.config.loading import CellFile
from scoopcell.devices.rpc_schema import DeviceKind
from scoopcell.devices.zenoh_config import make_zenoh_config
from scoopcell.devices.zenoh_node import DeviceNode


def _ur_arm(cell: CellFile, cfg: Any) -> Any:
    from scoopcell.devices.ur.rtde_arm import URConfig, URRtdeArm
    from scoopcell.planners.trajectory import MotionLimits
    from scoopcell.sim_cell.tray.cell import make_kinematics

    return URRtdeArm(
        URConfig(**cfg.model_dump(exclude={"backend"})),
        make_kinematics(cell),
        MotionLimits.from_safety(cell.safety),
        cell.gripper.T_flange_tcp(),
    )


def _sunrise_arm(cell: CellFile, cfg: Any) -> Any:
    from scoopcell.devices.kuka.sunrise_arm import SunriseConfig, SunriseIiwaArm
    from scoopcell.planners.trajectory import MotionLimits
    from scoopcell.sim_cell.tray.cell import make_kinematics

    return SunriseIiwaArm(
        SunriseConfig(**cfg.model_dump(exclude={"backend"})),
        make_kinematics(cell),
        MotionLimits.from_safety(cell.safety),
    )


def _dxl_gripper(cell: CellFile, cfg: Any) -> Any:
    from scoopcell.devices.dynamixel.dsg_gripper import DynamixelGripperConfig, DynamixelScoopGripper

    return DynamixelScoopGripper(DynamixelGripperConfig(**cfg.model_dump(exclude={"backend"})), cell.gripper)


def _esp32(cell: CellFile, cfg: Any) -> Any:
    from scoopcell.devices.esp32_camera import Esp32Camera, Esp32CameraConfig

    return Esp32Camera(Esp32CameraConfig(**cfg.model_dump(exclude={"backend"})))


def _netft(cell: CellFile, cfg: Any) -> Any:
    from scoopcell.devices.ati_netft import AtiNetFt, NetFtConfig

    return AtiNetFt(NetFtConfig(**cfg.model_dump(exclude={"backend"})))


def _ur_tcp(cell: CellFile, cfg: Any) -> Any:
    from scoopcell.devices.ur.tcp_force import URTcpForce

    return URTcpForce(cfg.host)


BACKENDS: dict[tuple[str, str], Callable[[CellFile, Any], Any]] = {
    ("arm", "ur_rtde"): _ur_arm,
    ("arm", "sunrise"): _sunrise_arm,
    ("gripper", "dynamixel"): _dxl_gripper,
    ("camera", "esp32"): _esp32,
    ("ft", "ati_netft"): _netft,
    ("ft", "ur_tcp"): _ur_tcp,
}


class NoSuchBackend(ValueError):
    """The cell file names no driver for that device, or one scoopcell does not have."""


def make_backend(cell: CellFile, kind: str, overrides: dict[str, Any]) -> Any:
    """The configured backend of device ``kind`` with command-line ``overrides`` applied."""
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
    factory = BACKENDS.get((kind, cfg.backend))
    if factory is None:
        raise NoSuchBackend(
            f"no {cfg.backend!r} backend for a {kind} (known: {sorted(b for k, b in BACKENDS if k == kind)})"
        )
    return factory(cell, cfg)


def run_device_process(
    cell: CellFile, kind: str, overrides: dict[str, Any], listen: list[str] | None, say=print
) -> int:
    """Connect the driver, serve it on zenoh until SIGINT/SIGTERM, then disconnect."""
    if kind not in get_args(DeviceKind):
        raise NoSuchBackend(f"no device kind {kind!r} (known: {', '.join(get_args(DeviceKind))})")
    backend = make_backend(cell, kind, overrides)
    z = cell.zenoh.with_endpoints(listen)
    backend.connect()
    with zenoh.open(make_zenoh_config(z)) as session:
        node = DeviceNode(
            session,
            cell.cell_id,
            kind,
            cast(DeviceKind, kind),  # checked above
            backend,
            state_period_s=z.state_period_s,
            frame_period_s=z.frame_period_s,
        )
        stop = threading.Event()
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda *_: stop.set())
        say(f"scoopcell device: {kind} ({type(backend).__name__}) serving on cell {cell.cell_id!r}")
        try:
            stop.wait()
        finally:
            node.close()
            backend.disconnect()
        return 0
