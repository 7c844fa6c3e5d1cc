"""Camera calibration maths: chessboard corners and OpenCV's pinhole + distortion fit."""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass
from pathlib import Path

import cv2
import numpy as np


@dataclass(frozen=True)
class Calibration:
    """Intrinsics of a camera: image size (px), camera matrix entries (px), distortion
    (OpenCV's k1 k2 p1 p2 k3), the RMS reprojection error (px) and how many views were used."""

    width_px: int
    height_px: int
    fx_px: float
    fy_px: float
    cx_px: float
    cy_px: float
    distortion: tuple[float, ...]
    rms_px: float
    views: int

    def save(self, path: Path) -> None:
        """Write the calibration as JSON."""
        path.write_text(json.dumps(asdict(self), indent=2), encoding="utf-8")

    @classmethod
    def load(cls, path: Path) -> Calibration:
        """Read a calibration written by ``save``; ValueError naming the file if it is not one."""
        try:
            d = json.loads(path.read_text(encoding="utf-8"))
            return cls(**{**d, "distortion": tuple(d["distortion"])})
        except (OSError, ValueError, TypeError, KeyError) as e:
            raise ValueError(f"{path}: not a camera calibration file: {e}") from e


def find_board(image_bgr: np.ndarray, board: tuple[int, int]) -> np.ndarray | None:
    """Sub-pixel inner-corner positions of a chessboard with ``board`` = (columns, rows) inner
    corners, or None when the board is not seen."""
    gray = cv2.cvtColor(image_bgr, cv2.COLOR_BGR2GRAY)
    # flags by keyword: the third positional argument is the corners' output array
    ok, corners = cv2.findChessboardCorners(
        gray, board, flags=cv2.CALIB_CB_ADAPTIVE_THRESH | cv2.CALIB_CB_NORMALIZE_IMAGE
    )
    if not ok:
        return None
    crit = (cv2.TERM_CRITERIA_EPS + cv2.TERM_CRITERIA_MAX_ITER, 30, 1e-3)
    return cv2.cornerSubPix(gray, corners, (5, 5), (-1, -1), crit)


def calibrate(
    images: list[np.ndarray], board: tuple[int, int], square_m: float, min_views: int = 5
) -> Calibration:
    """Fit intrinsics from images of a chessboard; ValueError if too few views show it."""
    if not images:
        raise ValueError("no images to calibrate from")
    h, w = images[0].shape[:2]
    obj = np.zeros((board[0] * board[1], 3), np.float32)
    obj[:, :2] = np.mgrid[0 : board[0], 0 : board[1]].T.reshape(-1, 2) * square_m
    obj_pts, img_pts = [], []
    for img in images:
        if img.shape[:2] != (h, w):
            raise ValueError("all calibration images must have the same size")
        c = find_board(img, board)
        if c is not None:
            obj_pts.append(obj)
            img_pts.append(c)
    if len(img_pts) < min_views:
        raise ValueError(
            f"the {board[0]}x{board[1]} board was found in {len(img_pts)} images, need at least {min_views}"
        )
    rms, K, dist, _, _ = cv2.calibrateCamera(obj_pts, img_pts, (w, h), None, None)
    return Calibration(
        w,
        h,
        float(K[0, 0]),
        float(K[1, 1]),
        float(K[0, 2]),
        float(K[1, 2]),
        tuple(float(x) for x in dist.ravel()[:5]),
        float(rms),
        len(img_pts),
    )
