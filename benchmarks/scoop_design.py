"""Benchmark of the scoop design's optimisation (thesis ch. 6.2.2: 170 s per object–wall pair
in MATLAB): the GA of one pair on one core, for each hand, over a spread of objects of the
YCB-like set and seeded wall yaws; prints one JSON object.

- <hand>_s_per_pair, <hand>_s_per_pair_max: mean and worst wall time of one pair (target ≤ 1 s).
- <hand>_mean_fitness, <hand>_generations: what the pairs reached, and in how many generations.

Usage: .venv/bin/python benchmarks/scoop_design.py [--pairs N]
Run it on an idle machine: the figure is one core's.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
from threadpoolctl import threadpool_limits  # noqa: E402

from scoopcell.app.config.objects import load_object_set  # noqa: E402
from scoopcell.app.scoop_design.design_scoops import HANDS, top_grasp_hand  # noqa: E402
from scoopcell.planners.scoop_design.optimise import optimise_pair  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--pairs", type=int, default=12, help="pairs per hand (default: %(default)s)")
    args = ap.parse_args()
    objects = load_object_set(ROOT / "config" / "objects" / "ycb_like.yaml")
    names = list(objects)[:: max(len(objects) // args.pairs, 1)][: args.pairs]
    rng = np.random.default_rng(6001)
    walls = rng.uniform(0.0, 2 * np.pi, len(names))
    out: dict[str, float] = {}
    with threadpool_limits(1):
        for hand_name in HANDS:
            hand = top_grasp_hand(hand_name)
            times, fits, gens = [], [], []
            for name, wall in zip(names, walls, strict=True):
                t0 = time.perf_counter()
                r = optimise_pair(objects[name], hand, float(wall), seed=1)
                times.append(time.perf_counter() - t0)
                fits.append(r.fitness)
                gens.append(r.generations)
            out[f"{hand_name}_s_per_pair"] = round(float(np.mean(times)), 3)
            out[f"{hand_name}_s_per_pair_max"] = round(float(np.max(times)), 3)
            out[f"{hand_name}_mean_fitness"] = round(float(np.mean(fits)), 4)
            out[f"{hand_name}_generations"] = round(float(np.mean(gens)), 1)
    out["pairs"] = len(names)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
