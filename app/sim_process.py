"""``scoopcell sim``: the simulated cell as zenoh device nodes, in one process and one world."""

from __future__ import annotations

import signal
import sys
import threading
from pathlib import Path

import numpy as np
import zenoh

from app.config import CellFile, load_cell, load_items, load_task, read_yaml
from app.sim_service import serve_sim_cell
from devices.zenoh_config import ZenohSettings, make_zenoh_config
from planners.cell_spec import ItemCatalogue
from sim_cell.cell import build_sim_cell
from sim_cell.scenes import place_free_item


def load_sim_config(path: Path) -> tuple[CellFile, ItemCatalogue, str | None, str | None, int]:
    """A cell file, or a task file (whose item is then placed in its source container)."""
    data = read_yaml(path)
    if isinstance(data, dict) and "task" in data:
        t = load_task(path)
        return t.cell, t.items, t.task.item, t.task.source, t.task.seed
    cell = load_cell(path)
    items = load_items(Path(__file__).resolve().parents[1] / "config" / "items" / "food.yaml")
    return cell, items, None, None, 0


def run_sim_process(
    path: Path, cell_id: str | None, listen: list[str] | None, gui: bool, seed: int | None, say=print
) -> int:
    """Serve the sim cell until SIGINT/SIGTERM; returns the exit code."""
    cell, items, item, source, task_seed = load_sim_config(path)
    cid = cell_id or cell.cell_id
    z: ZenohSettings = cell.zenoh
    if listen:
        z = z.model_copy(update={"listen": listen})
    seed = task_seed if seed is None else seed
    sim = build_sim_cell(cell, items, seed=seed, gui=gui)
    if item and source:
        place_free_item(sim.world, cell.container(source), item, np.random.default_rng(seed), (0.02, 0.02))
    session = zenoh.open(make_zenoh_config(z))
    served = serve_sim_cell(
        session, cid, sim, state_period_s=z.state_period_s, frame_period_s=z.frame_period_s
    )
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    where = ", ".join(z.listen) if z.listen else "zenoh's default endpoints"
    say(f"scoopcell sim: cell {cid!r} serving arm, gripper, camera, ft on {where}")
    sys.stdout.flush()
    try:
        stop.wait()
    finally:
        served.close()
        session.close()
        sim.close()
    return 0
