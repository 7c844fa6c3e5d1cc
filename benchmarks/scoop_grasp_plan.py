"""Benchmark of the SSG grasp planner (thesis ch. 3.2.2); prints one JSON object.

- ga_plan_s: median wall time of one f_o2 optimisation per object, over the eleven objects
  of Table 3.3 (one core; target < 2 s; the thesis's MATLAB planner took minutes).
- ga_plan_s_max: the slowest object.
- fitness_evals_per_s: grasp evaluations (closure + G + GII + scoop area) per second over all.

Usage: .venv/bin/python benchmarks/scoop_grasp_plan.py [--seed N]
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
from scoopcell.planners.scoop_grasp.plan import plan_scoop_grasp  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    plans = [plan_scoop_grasp(o, "f_o2", seed=args.seed) for o in load_object_set().values()]
    times = [p.time_s for p in plans]
    print(
        json.dumps(
            {
                "ga_plan_s": round(statistics.median(times), 4),
                "ga_plan_s_max": round(max(times), 4),
                "fitness_evals_per_s": round(sum(p.evaluations for p in plans) / sum(times), 1),
                "per_object_s": {p.object: p.time_s for p in plans},
            }
        )
    )


if __name__ == "__main__":
    main()
