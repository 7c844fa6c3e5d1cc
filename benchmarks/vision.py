"""Benchmark of the ch. 8.2.2 food detection on a 1280×1024 frame; prints one JSON object.

- detect_ms: median wall time of ``detect_food`` on one core (OpenCV limited to one thread),
  with the lens distortion of a calibrated wide lens applied to the measured points.
- detect_ms_full_resolution: the same with the floor examined at the camera's own 0.3 mm per
  pixel (``target_m_per_px`` = 0), as before the floor was shrunk to the decision's 1 mm.

Usage: .venv/bin/python benchmarks/vision.py [--runs N]
"""

from __future__ import annotations

import argparse
import json
import math
import statistics
import sys
import time
from pathlib import Path

import cv2
import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from scoopcell.vision.food_detection import ContainerView, DetectionSettings, detect_food  # noqa: E402
from scoopcell.vision.hsv import HsvRange  # noqa: E402


def frame() -> tuple[np.ndarray, np.ndarray, ContainerView]:
    """A 1280×1024 view of a white pan with three meatballs and two sausages."""
    K = np.array([[1000.0, 0, 640.0], [0, 1000.0, 512.0], [0, 0, 1]])
    h = 0.3
    img = np.full((1024, 1280, 3), 235, np.uint8)
    rng = np.random.default_rng(0)
    img = np.clip(img + rng.normal(0, 3, img.shape), 0, 255).astype(np.uint8)
    s = 1000 / h
    for x, y in ((-0.05, 0.03), (0.04, -0.05), (-0.08, -0.06)):
        cv2.circle(
            img, (round(640 + x * s), round(512 + y * s)), round(0.015 * s), (35, 60, 110), -1, cv2.LINE_AA
        )
    for (x, y), a in (((0.06, 0.05), 0.5), ((0.09, -0.02), -1.0)):
        box = cv2.boxPoints(((640 + x * s, 512 + y * s), (0.07 * s, 0.02 * s), math.degrees(a)))
        cv2.fillPoly(img, [box.astype(np.int32)], (70, 90, 190), cv2.LINE_AA)
    return img, K, ContainerView(camera_height_m=h, half_size_m=(0.15, 0.12))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=50)
    args = ap.parse_args()
    cv2.setNumThreads(1)
    img, K, view = frame()
    floor = HsvRange((0, 0, 150), (179, 60, 255))
    dist = (-0.32, 0.12, 0.001, -0.0008, -0.02)  # a wide lens's barrel distortion
    full = DetectionSettings(target_m_per_px=0.0)

    def median_ms(settings: DetectionSettings | None) -> float:
        times = []
        for _ in range(args.runs):
            t0 = time.perf_counter()
            detect_food(img, K, view, floor, settings, distortion=dist)
            times.append(time.perf_counter() - t0)
        return statistics.median(times) * 1e3

    found = detect_food(img, K, view, floor, distortion=dist)
    found_full = detect_food(img, K, view, floor, full, distortion=dist)
    shrunk_ms, full_ms = median_ms(None), median_ms(full)
    print(
        json.dumps(
            {
                "detect_ms": round(shrunk_ms, 2),
                "detect_ms_full_resolution": round(full_ms, 2),
                "items_found": len(found),
                "items_found_full_resolution": len(found_full),
                "frame_px": [1280, 1024],
            }
        )
    )


if __name__ == "__main__":
    main()
