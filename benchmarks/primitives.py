"""Benchmark of the learned primitives (thesis ch. 4) against the ch. 3 GA planner's ~130 ms
per plan; prints one JSON object.

- gmr_query_ms: the pre-grasp (GMR over d) and the path (GMR over t, 20 poses, in the world) for
  one object with the bounding-box model (its class included); median over the training boxes
  (target ≤ 2 ms).
- cnn_infer_ms: the shape CNN on one voxel grid, one core, median (target ≤ 10 ms).
- fit_s: ``primitives fit``'s models (both object models and the trajectories; no CNN) on the
  dataset.

Usage: .venv/bin/python benchmarks/primitives.py [--dataset runs/primitives/demos]
Needs a dataset (scoopcell demos generate); run it on an idle machine.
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

from scoopcell.app.primitives.dataset import read_dataset  # noqa: E402
from scoopcell.app.primitives.fit import fit_models  # noqa: E402
from scoopcell.planners.primitives.library import PrimitivesChooser  # noqa: E402
from scoopcell.planners.primitives.object_model import ObjectFrame  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--dataset", default="runs/primitives/demos", help="demonstrations (default: %(default)s)"
    )
    args = ap.parse_args()
    episodes = read_dataset(Path(args.dataset))
    out: dict[str, float] = {}
    with threadpool_limits(1):
        t0 = time.perf_counter()
        models = fit_models(episodes, seed=0)
        out["fit_s"] = round(time.perf_counter() - t0, 3)
        chooser = PrimitivesChooser(models["bbox"])
        times = []
        for e in episodes:
            frame = ObjectFrame(e.T_world_object, e.lwh_m)
            t0 = time.perf_counter()
            try:
                chooser.choose(frame, e.cloud_world_m, None)
            except ValueError:
                continue  # a class with no primitive: nothing to time
            times.append(time.perf_counter() - t0)
        out["gmr_query_ms"] = round(1e3 * float(np.median(times)), 3)
        out["gmr_query_ms_max"] = round(1e3 * float(np.max(times)), 3)
        import torch

        from scoopcell.app.primitives.shape_cnn import shape_grid
        from scoopcell.planners.learning.voxel_cnn import VoxelCnn, predict

        torch.set_num_threads(1)
        net = VoxelCnn(4, 32, in_channels=2)
        grids = [
            shape_grid(e.cloud_world_m, ObjectFrame(e.T_world_object, e.lwh_m))[None] for e in episodes[:50]
        ]
        predict(net, grids[0])
        cnn = []
        for g in grids:
            t0 = time.perf_counter()
            predict(net, g)
            cnn.append(time.perf_counter() - t0)
        out["cnn_infer_ms"] = round(1e3 * float(np.median(cnn)), 3)
    out["episodes"] = len(episodes)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
