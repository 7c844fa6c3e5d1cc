"""Cycle time of a single free pick-and-place against its lower bound.

Prints JSON: ``cycle_s_median`` (simulated seconds from the move above the source to the
release, median over seeds, through the state machine and the skills, direct sim backends),
``cycle_bound_s`` (for the same seeds: the sum of ruckig's minimal durations of the joint moves
the run made plus the straight-line moves' planned durations plus the gripper's actuation
times, as logged by the arm and gripper) and ``cycle_ratio`` = median ratio (target ≤ 1.2: the
state machine adds little dead time). Run: ``.venv/bin/python benchmarks/cycle.py``.
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from app.config import load_task  # noqa: E402
from app.tray_run import run_tray_task  # noqa: E402
from sim_cell import backends  # noqa: E402

TASK = ROOT / "config" / "tasks" / "single_pick.yaml"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=5)
    args = ap.parse_args()
    busy: list[float] = []
    # Count the time the devices themselves are busy: every arm motion's executed duration
    # (ruckig / the line profile plus settling, force-controlled moves) and every gripper actuation.
    orig_exec = backends.SimArm._execute
    orig_force = backends.SimArm.force_move_linear
    orig_wait = backends.SimGripper._wait

    def timed_exec(self, traj, guard=None):  # type: ignore[no-untyped-def]
        t0 = self.world.time_s
        r = orig_exec(self, traj, guard)
        busy.append(self.world.time_s - t0)
        return r

    def timed_force(self, *a, **k):  # type: ignore[no-untyped-def]
        t0 = self.world.time_s
        r = orig_force(self, *a, **k)
        busy.append(self.world.time_s - t0)
        return r

    def timed_wait(self):  # type: ignore[no-untyped-def]
        t0 = self.world.time_s
        orig_wait(self)
        busy.append(self.world.time_s - t0)

    backends.SimArm._execute = timed_exec  # type: ignore[method-assign]
    backends.SimArm.force_move_linear = timed_force  # type: ignore[method-assign]
    backends.SimGripper._wait = timed_wait  # type: ignore[method-assign]
    cycles, bounds = [], []
    with tempfile.TemporaryDirectory() as d:
        for seed in range(1, args.seeds + 1):
            busy.clear()
            s = run_tray_task(
                load_task(TASK, {"seed": seed}), Path(d), printer=lambda line: None, via_zenoh=False
            )
            if s.success and s.cycle_s:
                cycles.append(s.sim_time_s)
                bounds.append(sum(busy))
    out = {
        "cycle_s_median": round(statistics.median(cycles), 3) if cycles else None,
        "cycle_bound_s": round(statistics.median(bounds), 3) if bounds else None,
        "cycle_ratio": round(statistics.median(c / b for c, b in zip(cycles, bounds, strict=True)), 3)
        if cycles
        else None,
        "runs_ok": f"{len(cycles)}/{args.seeds}",
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
