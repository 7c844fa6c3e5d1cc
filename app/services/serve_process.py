"""``scoopcell serve``: run the cell service until SIGINT/SIGTERM."""

from __future__ import annotations

import dataclasses
import signal
import sys
import threading
from pathlib import Path

import zenoh

from scoopcell.app.services.cell_service import CellService
from scoopcell.app.tray.task import load_task
from scoopcell.devices.zenoh_config import make_zenoh_config


def run_service_process(
    path: Path,
    cell_id: str | None,
    listen: list[str] | None,
    connect: list[str] | None,
    runs_dir: str | None,
    say=print,
) -> int:
    """Serve the cell controller of the task file ``path`` (its cell, items and what the
    sources hold; orders come with ``start``); the options override the cell file's."""
    resolved = load_task(path)
    cell = resolved.cell
    if cell_id:
        cell = cell.model_copy(update={"cell_id": cell_id})
    z = cell.zenoh
    if listen:
        z = z.model_copy(update={"listen": listen})
    if connect:
        z = z.model_copy(update={"connect": connect})
    cell = cell.model_copy(update={"zenoh": z})
    resolved = dataclasses.replace(resolved, cell=cell)
    with zenoh.open(make_zenoh_config(z)) as session:
        service = CellService(
            resolved, session, Path(runs_dir or resolved.task.runs_dir), say=say, connect=list(z.connect)
        )
        stop = threading.Event()
        for sig in (signal.SIGINT, signal.SIGTERM):
            signal.signal(sig, lambda *_: stop.set())
        where = ", ".join(z.listen) if z.listen else "zenoh's default endpoints"
        say(f"scoopcell serve: cell {cell.cell_id!r} on {where}; commands on scoopcell/{cell.cell_id}/cmd/*")
        sys.stdout.flush()
        try:
            stop.wait()
        finally:
            service.close()
            service.wait_idle(5.0)
        return 0
