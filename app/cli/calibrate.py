"""``scoopcell calibrate camera``: chessboard calibration from a folder of images or a live stream."""

from __future__ import annotations

import argparse
import json
import time
from dataclasses import asdict
from pathlib import Path

import cv2
import numpy as np

from scoopcell.app.cli.common import EXIT_BAD_INPUT, EXIT_OK, Subparsers, to_stderr
from scoopcell.devices.esp32_camera import Esp32Camera, Esp32CameraConfig
from scoopcell.vision.calibration import Calibration, calibrate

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


def _board(text: str) -> tuple[int, int]:
    try:
        c, r = (int(v) for v in text.lower().split("x"))
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"board must be COLSxROWS inner corners, e.g. 9x6, not {text!r}"
        ) from None
    return c, r


def register(sub: Subparsers) -> None:
    """Add ``calibrate`` to the command line."""
    cal = sub.add_parser("calibrate", help="calibrate a device (camera: chessboard intrinsics)")
    cal.add_argument("what", choices=["camera"])
    src = cal.add_mutually_exclusive_group(required=True)
    src.add_argument("--images", help="folder of chessboard images")
    src.add_argument("--url", help="live stream (rtsp:// or http:// MJPEG)")
    cal.add_argument("--frames", type=int, default=15, help="frames to grab from --url")
    cal.add_argument("--interval-s", type=float, default=1.0, help="seconds between grabbed frames")
    cal.add_argument("--board", type=_board, default=(9, 6), help="inner corners COLSxROWS (default 9x6)")
    cal.add_argument("--square-m", type=float, default=0.025, help="chessboard square size in metres")
    cal.add_argument("--out", required=True, help="calibration file to write (JSON)")
    cal.add_argument("--json", action="store_true")
    cal.set_defaults(func=calibrate_command)


def calibrate_command(args: argparse.Namespace) -> int:
    """Calibrate from the images or the stream and write the file."""
    try:
        if args.images:
            images = images_from_folder(Path(args.images))
        else:
            images = images_from_stream(args.url, args.frames, args.interval_s, say=to_stderr)
        cal = run_calibration(images, args.board, args.square_m, Path(args.out))
    except ValueError as e:
        to_stderr(f"scoopcell calibrate: {e}")
        return EXIT_BAD_INPUT
    if args.json:
        print(json.dumps(asdict(cal)))
    else:
        print(
            f"calibrated from {cal.views} views: fx={cal.fx_px:.1f} fy={cal.fy_px:.1f} "
            f"cx={cal.cx_px:.1f} cy={cal.cy_px:.1f} px, RMS {cal.rms_px:.3f} px -> {args.out}"
        )
    return EXIT_OK
