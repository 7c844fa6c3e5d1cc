"""Benchmark of one simulated scoop grasp on the SSG bench (thesis ch. 3); prints one JSON object.

- trial_wall_s: median wall time of one Experiment 1 trial (bench built, object placed, the
  whole scoop-grasp machine run, judged), over the objects given.
- realtime_factor: simulated seconds of the grasps per wall second.
- perceive_ms / plan_s: median wall time of the perception (render + segmentation) and of
  the GA plan inside a trial.

Usage: .venv/bin/python benchmarks/scoop_grasp_trial.py [--objects metal_bowl spring_clamp ...]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from scoopcell.app.config.objects import load_object_set  # noqa: E402
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell  # noqa: E402
from scoopcell.app.scoop_grasp.run import bench_grasp_settings  # noqa: E402
from scoopcell.behaviors.scoop_grasp.order import run_single_grasp  # noqa: E402
from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell  # noqa: E402


def one(name: str, seed: int) -> dict[str, float]:
    cell = load_ssg_cell(ROOT / "config" / "cells" / "ssg_iiwa.yaml")
    t0 = time.perf_counter()
    sim = build_ssg_sim_cell(cell, seed=seed)
    try:
        placed = sim.world.place_object(load_object_set()[name], cell.object_area_xy_m, 0.3)
        sim.world.advance(0.5)
        sim_t0 = sim.world.time_s
        marks: dict[str, float] = {}

        def note(event: str, data: dict) -> None:  # type: ignore[type-arg]
            if event == "scoop_grasp_state":
                marks[data["state"]] = time.perf_counter()

        start = time.perf_counter()
        run_single_grasp(
            sim.arm,
            sim.hand,
            sim.camera,
            cell.gripper.geometry(),
            bench_grasp_settings(cell),
            tuple(cell.arm.home_q_rad),
            on_event=note,
            held=lambda: sim.world.held_in_hand(
                placed, sim.arm.tcp_pose()[:3, 3], cell.container(cell.dropoff).pose.xyz_m[2]
            ),
            object_name=name,
        )
        wall = time.perf_counter() - t0
        return {
            "wall_s": wall,
            "sim_s": sim.world.time_s - sim_t0,
            "grasp_wall_s": time.perf_counter() - start,
            "perceive_ms": 1e3 * (marks.get("perceive", start) - start),
            "plan_s": marks.get("plan", start) - marks.get("perceive", start),
        }
    finally:
        sim.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--objects", nargs="+", default=["metal_bowl", "spring_clamp", "apple", "pasta_pack"])
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    runs = [one(o, args.seed) for o in args.objects]
    print(
        json.dumps(
            {
                "trial_wall_s": round(statistics.median(r["wall_s"] for r in runs), 3),
                "realtime_factor": round(
                    sum(r["sim_s"] for r in runs) / sum(r["grasp_wall_s"] for r in runs), 2
                ),
                "perceive_ms": round(statistics.median(r["perceive_ms"] for r in runs), 1),
                "plan_s": round(statistics.median(r["plan_s"] for r in runs), 3),
                "objects": args.objects,
            }
        )
    )


if __name__ == "__main__":
    main()
