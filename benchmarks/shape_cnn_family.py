"""How well the shape CNN (thesis ch. 4.3.1) names objects it never saw: the random shape
family of the CNN's own test (``tests/primitives/shape_scenes.py``: spheres and ellipsoids,
cylinders standing and lying, cups, rings and open boxes, boxes), each at a random yaw and
place on the table, seen by the bench's depth camera; prints one JSON object (``accuracy``,
``right``, ``objects``, the confusion ``true -> predicted: n``).

Usage: .venv/bin/python benchmarks/shape_cnn_family.py [--models runs/primitives/models]
       [--per-shape 15] [--seed 778]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
from collections import Counter
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from scoopcell.app.primitives.shape_cnn import ShapeClassifier  # noqa: E402
from scoopcell.planners.primitives.object_model import SHAPES, object_frame  # noqa: E402
from tests.primitives.shape_scenes import clouds  # noqa: E402


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--models", default="runs/primitives/models", help="(default: %(default)s)")
    ap.add_argument("--per-shape", type=int, default=15, help="objects of each shape (default: %(default)s)")
    ap.add_argument("--seed", type=int, default=778, help="(default: %(default)s)")
    args = ap.parse_args()
    classify = ShapeClassifier(Path(args.models))
    confusion: Counter[str] = Counter()
    with tempfile.TemporaryDirectory() as tmp:
        for i, shape in enumerate(SHAPES):
            for pts in clouds(shape, args.per_shape, args.seed + i, Path(tmp)):
                confusion[f"{shape} -> {classify(pts, object_frame(pts))}"] += 1
    n = sum(confusion.values())
    right = sum(v for k, v in confusion.items() if k.split(" -> ")[0] == k.split(" -> ")[1])
    print(
        json.dumps(
            {
                "models": args.models,
                "seed": args.seed,
                "objects": n,
                "right": right,
                "accuracy": round(right / max(n, 1), 3),
                "confusion": dict(sorted(confusion.items())),
            }
        )
    )


if __name__ == "__main__":
    main()
