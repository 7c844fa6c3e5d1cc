"""``scoopcell sim`` of the SSG bench: its device nodes in one process and one world."""

from __future__ import annotations

from pathlib import Path

import zenoh

from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.app.services.sim_process import _pace, _serve_until_signalled
from scoopcell.devices.zenoh_config import make_zenoh_config
from scoopcell.planners.objects import GraspObject


def run_ssg_sim_process(
    path: Path,
    cell_id: str | None,
    listen: list[str] | None,
    gui: bool,
    seed: int | None,
    objects: list[GraspObject],
    realtime: float | None = None,
    say=print,
    zenoh_config: str | None = None,
    connect: list[str] | None = None,
) -> int:
    """Serve an SSG bench (``gripper.model: ssg``) until SIGINT/SIGTERM, with ``objects``
    placed in a row across its object area; ``realtime``: simulated time paced to that factor
    of the wall clock once the objects have settled (None: as fast as the CPU allows)."""
    from scoopcell.app.scoop_grasp.sim_service import serve_ssg_bench
    from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell

    cell = load_ssg_cell(path)
    cid = cell_id or cell.cell_id
    z = cell.zenoh.with_endpoints(listen, connect, zenoh_config)
    sim = build_ssg_sim_cell(cell, seed=seed or 0, gui=gui)
    x0, y0 = cell.object_area_xy_m
    for k, obj in enumerate(objects):
        sim.world.place_object(obj, (x0, y0 + 0.2 * (k - (len(objects) - 1) / 2)), 0.0)
    sim.world.advance(0.5)
    sim.world.pace_to_wall_clock(realtime)
    with zenoh.open(make_zenoh_config(z)) as session:
        served = serve_ssg_bench(session, cid, sim, z.state_period_s)
        where = (
            ", ".join(z.listen) if z.listen else "loopback only (no --listen: an ephemeral port on 127.0.0.1)"
        )
        say(f"scoopcell sim: SSG bench {cid!r} serving arm, hand, camera, ft on {where}{_pace(realtime)}")
        return _serve_until_signalled(served, sim)
