"""``scoopcell calibrate camera``: chessboard calibration from a folder of images or a live stream."""

from __future__ import annotations

import time
from pathlib import Path

import cv2
import numpy as np

from devices.esp32_camera import Esp32Camera, Esp32CameraConfig
from vision.calibration import Calibration, calibrate

IMAGE_SUFFIXES = {".png", ".jpg", ".jpeg", ".bmp"}


def images_from_folder(folder: Path) -> list[np.ndarray]:
    """Every readable image in ``folder`` (sorted by name)."""
    if not folder.is_dir():
        raise ValueError(f"{folder}: not a folder of images")
    out = []
    for p in sorted(folder.iterdir()):
        if p.suffix.lower() in IMAGE_SUFFIXES:
            img = cv2.imread(str(p))
            if img is not None:
                out.append(img)
    return out


def images_from_stream(url: str, frames: int, interval_s: float, say=print) -> list[np.ndarray]:
    """``frames`` images from a live stream, ``interval_s`` apart (move the board between them)."""
    out: list[np.ndarray] = []
    with Esp32Camera(Esp32CameraConfig(url=url, stale_after_s=2.0)) as cam:
        deadline = time.monotonic() + 10.0
        while cam.frame_age_s() is None and time.monotonic() < deadline:
            time.sleep(0.05)
        while len(out) < frames:
            out.append(cam.read().image_bgr.copy())
            say(f"captured {len(out)}/{frames}")
            time.sleep(interval_s)
    return out


def run_calibration(
    images: list[np.ndarray], board: tuple[int, int], square_m: float, out: Path
) -> Calibration:
    """Calibrate and write the file; ValueError (bad input) if the board is not seen enough."""
    cal = calibrate(images, board, square_m)
    out.parent.mkdir(parents=True, exist_ok=True)
    cal.save(out)
    return cal
