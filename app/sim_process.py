"""``scoopcell sim``: the simulated cell as zenoh device nodes, in one process and one world."""

from __future__ import annotations

import signal
import sys
import threading
from pathlib import Path

import numpy as np
import zenoh

from app.config import CellFile, TrayTask, load_cell, load_items, load_task, read_yaml
from app.sim_service import serve_sim_cell
from app.tray_run import fill_sources, items_report
from devices.zenoh_config import ZenohSettings, make_zenoh_config
from planners.cell_spec import ItemCatalogue
from sim_cell.cell import build_sim_cell


def load_sim_config(path: Path) -> tuple[CellFile, ItemCatalogue, TrayTask | None, int]:
    """A cell file, or a task file (whose sources are then filled as ``scoopcell run`` does)."""
    data = read_yaml(path)
    if isinstance(data, dict) and "task" in data:
        t = load_task(path)
        return t.cell, t.items, t.task, t.task.seed
    cell = load_cell(path)
    items = load_items(Path(__file__).resolve().parents[1] / "config" / "items" / "food.yaml")
    return cell, items, None, 0


def _serve_until_signalled(served, session: zenoh.Session, sim) -> int:  # type: ignore[no-untyped-def]
    """Wait for SIGINT/SIGTERM, then withdraw the nodes, close the session and the world."""
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    sys.stdout.flush()
    try:
        stop.wait()
    finally:
        served.close()
        session.close()
        sim.close()
    return 0


def run_ssg_sim_process(
    path: Path,
    cell_id: str | None,
    listen: list[str] | None,
    gui: bool,
    seed: int | None,
    objects: list[str],
    say=print,
) -> int:
    """Serve an SSG bench (``gripper.model: ssg``) until SIGINT/SIGTERM, with the named
    Table 3.3 objects placed in a row across its object area."""
    from app.config import load_ssg_cell
    from app.ssg_service import serve_ssg_bench
    from planners.ssg_objects import grasp_objects
    from sim_cell.ssg_cell import build_ssg_sim_cell

    cell = load_ssg_cell(path)
    cid = cell_id or cell.cell_id
    z: ZenohSettings = cell.zenoh
    if listen:
        z = z.model_copy(update={"listen": listen})
    sim = build_ssg_sim_cell(cell, seed=seed or 0, gui=gui)
    known = grasp_objects()
    x0, y0 = cell.object_area_xy_m
    for k, name in enumerate(objects):
        sim.world.place_object(known[name], (x0, y0 + 0.2 * (k - (len(objects) - 1) / 2)), 0.0)
    sim.world.advance(0.5)
    session = zenoh.open(make_zenoh_config(z))
    served = serve_ssg_bench(session, cid, sim, z.state_period_s)
    where = ", ".join(z.listen) if z.listen else "zenoh's default endpoints"
    say(f"scoopcell sim: SSG bench {cid!r} serving arm, hand, camera, ft on {where}")
    return _serve_until_signalled(served, session, sim)


def run_sim_process(
    path: Path, cell_id: str | None, listen: list[str] | None, gui: bool, seed: int | None, say=print
) -> int:
    """Serve the sim cell until SIGINT/SIGTERM; returns the exit code."""
    cell, items, task, task_seed = load_sim_config(path)
    cid = cell_id or cell.cell_id
    z: ZenohSettings = cell.zenoh
    if listen:
        z = z.model_copy(update={"listen": listen})
    seed = task_seed if seed is None else seed
    sim = build_sim_cell(cell, items, seed=seed, gui=gui)
    spawned = []
    if task is not None:
        for got in fill_sources(sim.world, task, cell, np.random.default_rng(seed)).values():
            spawned += got
    session = zenoh.open(make_zenoh_config(z))
    served = serve_sim_cell(
        session, cid, sim, state_period_s=z.state_period_s, frame_period_s=z.frame_period_s
    )
    served.serve_control(lambda: items_report(sim.world, spawned, cell))
    where = ", ".join(z.listen) if z.listen else "zenoh's default endpoints"
    say(f"scoopcell sim: cell {cid!r} serving arm, gripper, camera, ft on {where}")
    say(f"  fault injection on scoopcell/{cid}/sim/fault, item locations on scoopcell/{cid}/sim/items")
    return _serve_until_signalled(served, session, sim)
