"""``scoopcell sim`` of a tray cell: its device nodes in one process and one world."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np
import zenoh
from pydantic import ValidationError

from scoopcell.app.config.kinds import PACKAGE_ROOT
from scoopcell.app.config.loading import CellFile, load_cell, load_items, read_yaml
from scoopcell.app.services.sim_process import _pace, _serve_until_signalled
from scoopcell.app.tray.run import fill_sources, items_report
from scoopcell.app.tray.sim_service import serve_sim_cell
from scoopcell.app.tray.task import SourceFill, TrayTask, load_task
from scoopcell.devices.zenoh_config import make_zenoh_config
from scoopcell.planners.tray.cell_spec import ItemCatalogue
from scoopcell.sim_cell.tray.cell import SimCell, build_sim_cell
from scoopcell.sim_cell.tray.world import SpawnedItem


def load_sim_config(path: Path) -> tuple[CellFile, ItemCatalogue, TrayTask | None, int]:
    """A cell file, or a task file (whose sources are then filled as ``scoopcell run`` does)."""
    data = read_yaml(path)
    if isinstance(data, dict) and isinstance(data.get("cell"), str):  # a task file names its cell
        t = load_task(path)
        return t.cell, t.items, t.task, t.task.seed
    cell = load_cell(path)
    items = load_items(PACKAGE_ROOT / "config" / "items" / "food.yaml")  # the food a bare cell file serves
    return cell, items, None, 0


def restock(
    sim: SimCell, cell: CellFile, items: ItemCatalogue, spawned: list[SpawnedItem], body: dict[str, Any]
) -> dict[str, Any]:
    """One ``sim/restock``: every item leaves the world (the tray cleared, the pans emptied),
    then the sources are filled as ``body["sources"]`` says ({container: {item, count,
    layout}}), seeded by ``body["seed"]`` (default 0); ``spawned`` is updated in place (the
    items ``sim/items`` reports). ValueError names what does not fit."""
    if set(body) - {"sources", "seed"} or not isinstance(body.get("sources"), dict):
        raise ValueError('expected {"sources": {container: {item, count}}, "seed": N}')
    seed = body.get("seed", 0)
    if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
        raise ValueError("seed must be a non-negative integer")
    try:
        fills = {str(k): SourceFill.model_validate(v) for k, v in body["sources"].items()}
    except ValidationError as e:
        raise ValueError(f"sources: {e.errors()[0]['msg']}") from None
    known = {c.name for c in cell.containers if c.role == "source"}
    for name, fill in fills.items():
        if name not in known:
            raise ValueError(f"sources.{name}: not a source container (known: {sorted(known)})")
        if fill.item not in items.items:
            raise ValueError(f"sources.{name}.item: unknown item {fill.item!r}")
    with sim.world.lock:
        sim.world.remove_items()
        spawned.clear()
        try:
            got = fill_sources(sim.world, fills, cell, np.random.default_rng(seed))
        except ValueError as e:
            raise ValueError(f"sources: {e}") from None
        for items_here in got.values():
            spawned += items_here
    return {"spawned": {name: len(v) for name, v in got.items()}}


def run_sim_process(
    path: Path,
    cell_id: str | None,
    listen: list[str] | None,
    gui: bool,
    seed: int | None,
    realtime: float | None = None,
    say=print,
    zenoh_config: str | None = None,
    connect: list[str] | None = None,
) -> int:
    """Serve the sim cell until SIGINT/SIGTERM; returns the exit code. ``realtime``: simulated
    time paced to that factor of the wall clock once the food has settled (None: as fast as the
    CPU allows)."""
    cell, items, task, task_seed = load_sim_config(path)
    cid = cell_id or cell.cell_id
    z = cell.zenoh.with_endpoints(listen, connect, zenoh_config)
    seed = task_seed if seed is None else seed
    sim = build_sim_cell(cell, items, seed=seed, gui=gui)
    spawned = []
    if task is not None:
        for got in fill_sources(sim.world, task.sources, cell, np.random.default_rng(seed)).values():
            spawned += got
    sim.world.pace_to_wall_clock(realtime)
    with zenoh.open(make_zenoh_config(z)) as session:
        served = serve_sim_cell(
            session, cid, sim, state_period_s=z.state_period_s, frame_period_s=z.frame_period_s
        )
        served.serve_control(
            lambda: items_report(sim.world, spawned, cell),
            lambda body: restock(sim, cell, items, spawned, body),
        )
        where = (
            ", ".join(z.listen) if z.listen else "loopback only (no --listen: an ephemeral port on 127.0.0.1)"
        )
        say(f"scoopcell sim: cell {cid!r} serving arm, gripper, camera, ft on {where}{_pace(realtime)}")
        say(
            f"  fault injection on scoopcell/{cid}/sim/fault, item locations on scoopcell/{cid}/sim/items,"
            f" restocking on scoopcell/{cid}/sim/restock"
        )
        return _serve_until_signalled(served, sim)
