"""How well the shape CNN (thesis ch. 4.3.1) names objects it never saw: a seeded random
family of boxes, cylinders (a third lying), spheres and ellipsoids, cups and open boxes, each
set on the primitives bench's table at a random yaw and seen by its depth camera; prints one
JSON object (``accuracy``, ``right``, ``objects``, the confusion ``true -> predicted: n``, the
objects named wrong).

Usage: .venv/bin/python benchmarks/shape_cnn_family.py [--models runs/primitives/models]
       [--per-shape 15] [--seed 778] [--workers 2]
"""

from __future__ import annotations

import argparse
import json
import math
import sys
import tempfile
from collections import Counter
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
import yaml  # noqa: E402

CELL = ROOT / "config" / "cells" / "ssg_ur5_primitives.yaml"


def family(rng: np.random.Generator, per_shape: int) -> list[dict[str, Any]]:
    """``per_shape`` objects of each of the four shape classes, sizes drawn from ranges the
    SSG grasps (m)."""
    u = rng.uniform
    out: list[dict[str, Any]] = []
    for i in range(per_shape):
        length, width = sorted(u(0.03, 0.16, 2))
        out.append(
            {
                "name": f"box{i}",
                "shape": "box",
                "size_m": [length, width, u(0.03, 0.16)],
                "shape_class": "cuboid",
            }
        )
        lying = {"axis": "x"} if i % 3 == 0 else {}
        out.append(
            {
                "name": f"cylinder{i}",
                "shape": "cylinder",
                "radius_m": u(0.018, 0.065),
                "length_m": u(0.06, 0.25),
            }
            | lying
            | {"shape_class": "cylinder"}
        )
        a, b, c = u(0.02, 0.05, 3)
        round_ = (
            {"shape": "ellipsoid", "radii_m": [a, b, min(c, 1.2 * min(a, b))]}
            if i % 2
            else {"shape": "sphere", "radius_m": a}
        )
        out.append({"name": f"round{i}"} | round_ | {"shape_class": "sphere"})
        if i % 2:
            r = u(0.03, 0.07)
            hollow = {
                "shape": "cup",
                "bottom_radius_m": r,
                "top_radius_m": r * u(0.9, 1.5),
                "height_m": u(0.04, 0.13),
            }
        else:
            hollow = {"shape": "open_box", "size_m": [u(0.06, 0.14), u(0.06, 0.14), u(0.04, 0.11)]}
        out.append({"name": f"hollow{i}"} | hollow | {"wall_m": 0.003, "shape_class": "hollow"})
    for o in out:
        o.update({"mass_kg": 0.06, "rgba": [0.5, 0.5, 0.5, 1]})
    return [
        {
            k: (np.round(v, 4).tolist() if isinstance(v, (list, np.ndarray, float)) else v)
            for k, v in o.items()
        }
        for o in out
    ]


def seen(job: tuple[str, str, int]) -> tuple[str, str | None, np.ndarray | None]:
    """The object's cloud as the bench's camera sees it (None where nothing was seen)."""
    from scoopcell.app.config.objects import load_object_set
    from scoopcell.app.config.primitives_grasp import grasp_settings
    from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
    from scoopcell.behaviors.primitives.executor import perceive_object
    from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell

    objects_path, name, seed = job
    cell = load_ssg_cell(CELL)
    obj = load_object_set(Path(objects_path))[name]
    rng = np.random.default_rng(seed)
    sim = build_ssg_sim_cell(cell, seed=seed)
    try:
        x, y = cell.object_area_xy_m
        xy = (x + rng.uniform(-0.03, 0.03), y + rng.uniform(-0.03, 0.03))
        sim.world.place_object(obj, xy, rng.uniform(-math.pi, math.pi), 0.5)
        sim.world.step(120)
        return name, obj.shape_class, perceive_object(sim.camera.read_rgbd(), grasp_settings(cell, seed))
    except ValueError:
        return name, obj.shape_class, None
    finally:
        sim.close()


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", default="runs/primitives/models", help="(default: %(default)s)")
    ap.add_argument("--per-shape", type=int, default=15, help="objects of each shape (default: %(default)s)")
    ap.add_argument("--seed", type=int, default=778, help="(default: %(default)s)")
    ap.add_argument("--workers", type=int, default=2, help="(default: %(default)s)")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "family.yaml"
        objs = family(np.random.default_rng(args.seed), args.per_shape)
        path.write_text(yaml.safe_dump({"objects": objs}), encoding="utf-8")
        jobs = [(str(path), o["name"], args.seed * 1000 + i) for i, o in enumerate(objs)]
        with ProcessPoolExecutor(args.workers) as pool:
            views = [v for v in pool.map(seen, jobs) if v[2] is not None and len(v[2]) >= 20]
    from scoopcell.app.primitives.shape_cnn import ShapeClassifier  # torch: after the workers' fork
    from scoopcell.planners.primitives.object_model import object_frame

    classify = ShapeClassifier(Path(args.models))
    confusion: Counter[str] = Counter()
    wrong = []
    for name, truth, pts in views:
        guess = classify(pts, object_frame(pts))
        confusion[f"{truth} -> {guess}"] += 1
        if guess != truth:
            wrong.append(name)
    right = len(views) - len(wrong)
    print(
        json.dumps(
            {
                "models": args.models,
                "seed": args.seed,
                "objects": len(views),
                "right": right,
                "accuracy": round(right / max(len(views), 1), 3),
                "confusion": dict(sorted(confusion.items())),
                "wrong": wrong,
            }
        )
    )


if __name__ == "__main__":
    main()
