"""``scoopcell serve``: run the cell service of the task file's system until SIGINT/SIGTERM."""

from __future__ import annotations

import dataclasses
import signal
import sys
import threading
from collections.abc import Callable
from pathlib import Path
from typing import Any

import zenoh

from scoopcell.app.config.kinds import read_kind
from scoopcell.app.config.loading import ConfigError
from scoopcell.app.services.cell_service import CellServiceBase, Printer
from scoopcell.devices.zenoh_config import ZenohSettings, make_zenoh_config

# What serving a system needs: its cell id and zenoh settings, and how to build its service.
ServicePlan = tuple[str, ZenohSettings, Callable[[zenoh.Session, Printer], CellServiceBase]]


def _tray(
    path: Path,
    cell_id: str | None,
    listen: list[str] | None,
    connect: list[str] | None,
    runs_dir: str | None,
    zenoh_config: str | None,
) -> ServicePlan:
    from scoopcell.app.tray.service import TrayCellService
    from scoopcell.app.tray.task import load_task

    resolved = load_task(path)
    z = resolved.cell.zenoh.with_endpoints(listen, connect, zenoh_config)
    cell = resolved.cell.model_copy(update={"zenoh": z, **({"cell_id": cell_id} if cell_id else {})})
    resolved = dataclasses.replace(resolved, cell=cell)
    out = Path(runs_dir or resolved.task.runs_dir)
    return cell.cell_id, z, lambda s, say: TrayCellService(resolved, s, out, say=say, connect=list(z.connect))


def _with_endpoints(
    resolved: Any,
    cell_id: str | None,
    listen: list[str] | None,
    connect: list[str] | None,
    zenoh_config: str | None,
) -> Any:
    """A resolved task (a dataclass with ``cell``) with the command line's endpoints and cell id."""
    z = resolved.cell.zenoh.with_endpoints(listen, connect, zenoh_config)
    cell = resolved.cell.model_copy(update={"zenoh": z, **({"cell_id": cell_id} if cell_id else {})})
    return dataclasses.replace(resolved, cell=cell)


def _plan(resolved: Any, runs_dir: str | None, service: Callable[..., CellServiceBase]) -> ServicePlan:
    """What serving a resolved SSG-cell task needs (its cell id, zenoh settings, service)."""
    out = Path(runs_dir or resolved.task.runs_dir)
    return resolved.cell.cell_id, resolved.cell.zenoh, lambda s, say: service(resolved, s, out, say=say)


def _scoop_grasp(
    path: Path,
    cell_id: str | None,
    listen: list[str] | None,
    connect: list[str] | None,
    runs_dir: str | None,
    zenoh_config: str | None,
) -> ServicePlan:
    from scoopcell.app.scoop_grasp.service import ScoopGraspService
    from scoopcell.app.scoop_grasp.task import load_grasp_task

    resolved = _with_endpoints(load_grasp_task(path), cell_id, listen, connect, zenoh_config)
    return _plan(resolved, runs_dir, ScoopGraspService)


def _primitives(
    path: Path,
    cell_id: str | None,
    listen: list[str] | None,
    connect: list[str] | None,
    runs_dir: str | None,
    zenoh_config: str | None,
) -> ServicePlan:
    from scoopcell.app.services.primitives_service import PrimitivesService, load_primitives_task

    resolved = _with_endpoints(load_primitives_task(path), cell_id, listen, connect, zenoh_config)
    return _plan(resolved, runs_dir, PrimitivesService)


def _declutter(
    path: Path,
    cell_id: str | None,
    listen: list[str] | None,
    connect: list[str] | None,
    runs_dir: str | None,
    zenoh_config: str | None,
) -> ServicePlan:
    from scoopcell.app.services.declutter_service import DeclutterService, load_declutter_task

    resolved = _with_endpoints(load_declutter_task(path), cell_id, listen, connect, zenoh_config)
    return _plan(resolved, runs_dir, DeclutterService)


SERVICES: dict[str, Callable[..., ServicePlan]] = {
    "tray": _tray,
    "scoop_grasp": _scoop_grasp,
    "primitives": _primitives,
    "declutter": _declutter,
}


def run_service_process(
    path: Path,
    cell_id: str | None,
    listen: list[str] | None,
    connect: list[str] | None,
    runs_dir: str | None,
    say: Printer = print,
    record: bool = False,
    zenoh_config: str | None = None,
) -> int:
    """Serve the cell controller of the task file ``path`` (its system by ``kind:``; orders
    come with ``start``); the options override the cell file's. ``record``: each order is
    recorded for rerun in its run folder."""
    kind = read_kind(path)
    if kind not in SERVICES:
        raise ConfigError(
            f"{path}: field kind: {kind!r} has no cell service to serve (one of {', '.join(SERVICES)})"
        )
    cid, z, make_service = SERVICES[kind](path, cell_id, listen, connect, runs_dir, zenoh_config)
    with zenoh.open(make_zenoh_config(z)) as session:
        service = make_service(session, say)
        service.record_runs = record
        stop = threading.Event()
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda *_: stop.set())
        where = (
            ", ".join(z.listen) if z.listen else "loopback only (no --listen: an ephemeral port on 127.0.0.1)"
        )
        say(f"scoopcell serve: cell {cid!r} on {where}; commands on scoopcell/{cid}/cmd/*")
        sys.stdout.flush()
        try:
            stop.wait()
        finally:
            service.close()
            service.wait_idle(5.0)
        return 0
