"""Benchmark of the SSG grasp planner (thesis ch. 3.2.2) as the bench runs it
(``plan_on_bench``: the table's bounds, wider where nothing within is feasible); prints one
JSON object.

- ga_plan_s: median wall time of one f_o2 optimisation, over every object of the objects file
  and every seed (one core; target ≤ 0.5 s, none above 2 s; the thesis's MATLAB planner took
  minutes).
- ga_plan_s_max: the slowest plan.
- fitness_evals_per_s: grasp evaluations (closure + G + GII + scoop area) per second over all.
- fitness_spread: per object, the best fitness's min, median and max over the seeds and
  (max − min) / median — how steady the GA's result is.

Usage: .venv/bin/python benchmarks/scoop_grasp_plan.py [--seeds 10] [--objects FILE]
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import sys
from pathlib import Path

os.environ.setdefault("OMP_NUM_THREADS", "1")  # one core, as the target says
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from scoopcell.app.config.objects import load_object_set  # noqa: E402
from scoopcell.planners.scoop_grasp.plan import plan_on_bench  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=10, help="seeds per object (0 … N−1)")
    ap.add_argument("--objects", default=None, help="objects file (default: Table 3.3's)")
    args = ap.parse_args()
    times, evals, spread = [], 0, {}
    for obj in load_object_set(args.objects).values():
        plans = [plan_on_bench(obj, "f_o2", seed=s) for s in range(args.seeds)]
        f = [p.fitness for p in plans]
        times += [p.time_s for p in plans]
        evals += sum(p.evaluations for p in plans)
        med = statistics.median(f)
        spread[obj.name] = {
            "min": round(min(f), 4),
            "median": round(med, 4),
            "max": round(max(f), 4),
            "relative": round((max(f) - min(f)) / med, 4) if med > 0 else None,
        }
    print(
        json.dumps(
            {
                "ga_plan_s": round(statistics.median(times), 4),
                "ga_plan_s_max": round(max(times), 4),
                "fitness_evals_per_s": round(evals / sum(times), 1),
                "seeds": args.seeds,
                "fitness_spread": spread,
            }
        )
    )


if __name__ == "__main__":
    main()
