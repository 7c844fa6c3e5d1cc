"""Cycle time of a single free pick-and-place against its lower bound.

The simulated clock runs only while a device moves, so the controller's own time (vision,
planning, state machine, zenoh messages) is measured on the wall clock and added: for each run,
``cycle_s`` = the devices' busy time (simulated s: every arm motion from its ruckig / line
profile through settling, every force-controlled move, every gripper actuation) + the wall time
the controller spent outside device calls (the calls go through zenoh, as in ``scoopcell run``).
``cycle_bound_s`` is the busy time alone; ``cycle_ratio`` = cycle_s / cycle_bound_s (target
≤ 1.2: the state machine adds little dead time). Prints one JSON object with the medians.
Run: ``.venv/bin/python benchmarks/cycle.py [--seeds N]``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from scoopcell.app.tray.run import run_tray_task  # noqa: E402
from scoopcell.app.tray.task import load_task  # noqa: E402
from scoopcell.sim_cell import backends  # noqa: E402
from scoopcell.sim_cell.grippers import dsg_backend  # noqa: E402

TASK = ROOT / "config" / "tasks" / "single_pick.yaml"


class BusyClock:
    """Sums, over device calls, the simulated time they advance and the wall time they take."""

    def __init__(self) -> None:
        self.sim_s = 0.0
        self.wall_s = 0.0

    def wrap(self, fn: Callable[..., Any]) -> Callable[..., Any]:
        def timed(dev: Any, *a: Any, **k: Any) -> Any:
            t_sim, t_wall = dev.world.time_s, time.perf_counter()
            try:
                return fn(dev, *a, **k)
            finally:
                self.sim_s += dev.world.time_s - t_sim
                self.wall_s += time.perf_counter() - t_wall

        return timed


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    args = ap.parse_args()
    clock = BusyClock()
    for cls, names in (
        (backends.SimArm, ("_execute", "force_move_linear")),
        (dsg_backend.SimGripper, ("_wait",)),
        (backends.SimCamera, ("read",)),
    ):
        for name in names:
            setattr(cls, name, clock.wrap(getattr(cls, name)))
    cycles, bounds, overheads = [], [], []
    with tempfile.TemporaryDirectory() as d:
        for seed in range(1, args.seeds + 1):
            clock.sim_s = clock.wall_s = 0.0
            s = run_tray_task(load_task(TASK, {"seed": seed}), Path(d), printer=lambda line: None)
            if not s.success:
                continue
            overhead = s.wall_time_s - clock.wall_s  # the controller's own time, outside the devices
            cycles.append(clock.sim_s + overhead)
            bounds.append(clock.sim_s)
            overheads.append(overhead)
    out = {
        "cycle_s_median": round(statistics.median(cycles), 3) if cycles else None,
        "cycle_bound_s": round(statistics.median(bounds), 3) if bounds else None,
        "cycle_ratio": round(statistics.median(c / b for c, b in zip(cycles, bounds, strict=True)), 3)
        if cycles
        else None,
        "controller_overhead_s": round(statistics.median(overheads), 3) if overheads else None,
        "runs_ok": f"{len(cycles)}/{args.seeds}",
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
