"""Colour-blob detection of food items in a top-down image, and pixel → floor-plane maths.

A first cut of the ch. 8.2.2 pipeline: HSV thresholding, a 7×7 Gaussian blur, contours,
an area threshold against noise, and each blob's centre and principal axis (PCA of its
pixels). Pure numpy/OpenCV: images in, dataclasses out.
"""

from __future__ import annotations

import colorsys
from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class HsvRange:
    """An OpenCV HSV range (H in 0..179, S and V in 0..255), inclusive."""

    low: tuple[int, int, int]
    high: tuple[int, int, int]

    @classmethod
    def around_rgb(
        cls, rgb: tuple[int, int, int], hue_tol: int = 10, min_sat: int = 60, min_val: int = 40
    ) -> HsvRange:
        """A range around an item's nominal colour: ±``hue_tol`` in hue, any shade above minima."""
        h, _, _ = colorsys.rgb_to_hsv(*(c / 255.0 for c in rgb))
        hc = round(h * 179)
        return cls((max(hc - hue_tol, 0), min_sat, min_val), (min(hc + hue_tol, 179), 255, 255))


@dataclass(frozen=True)
class Blob:
    """One detected region: centre (px), area (px²), long-axis angle (rad, image x toward y)
    and extents along its long and short axes (px)."""

    centre_px: tuple[float, float]
    area_px: float
    angle_rad: float
    length_px: float
    width_px: float


def detect_blobs(image_bgr: np.ndarray, colour: HsvRange, min_area_px: float = 30.0) -> list[Blob]:
    """Blobs of ``colour`` in ``image_bgr``, largest first."""
    if image_bgr.ndim != 3 or image_bgr.shape[2] != 3 or image_bgr.dtype != np.uint8:
        raise ValueError(
            f"expected an H×W×3 uint8 BGR image, got shape {image_bgr.shape} dtype {image_bgr.dtype}"
        )
    blurred = cv2.GaussianBlur(image_bgr, (7, 7), 0)
    hsv = cv2.cvtColor(blurred, cv2.COLOR_BGR2HSV)
    mask = cv2.inRange(hsv, np.array(colour.low, np.uint8), np.array(colour.high, np.uint8))
    contours, _ = cv2.findContours(mask, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    blobs = []
    for c in contours:
        hull = cv2.convexHull(c)
        area = float(cv2.contourArea(hull))
        if area < min_area_px:
            continue
        pts = c.reshape(-1, 2).astype(float)
        centre = pts.mean(axis=0)
        cov = np.cov((pts - centre).T) if len(pts) > 2 else np.eye(2)
        _evals, evecs = np.linalg.eigh(cov)
        major = evecs[:, 1]
        proj_major = (pts - centre) @ major
        proj_minor = (pts - centre) @ evecs[:, 0]
        m = cv2.moments(hull)
        if m["m00"] > 0:
            centre = np.array([m["m10"] / m["m00"], m["m01"] / m["m00"]])
        blobs.append(
            Blob(
                centre_px=(float(centre[0]), float(centre[1])),
                area_px=area,
                angle_rad=float(np.arctan2(major[1], major[0])),
                length_px=float(np.ptp(proj_major)),
                width_px=float(np.ptp(proj_minor)),
            )
        )
    return sorted(blobs, key=lambda b: -b.area_px)


def pixel_to_plane(
    pixel: tuple[float, float], K: np.ndarray, T_world_camera: np.ndarray, plane_z_m: float
) -> np.ndarray:
    """Where the camera ray through ``pixel`` meets the horizontal plane z = ``plane_z_m`` (world, m).

    ``T_world_camera`` uses OpenCV camera axes (z forward, x right, y down).
    """
    ray_cam = np.linalg.solve(K, np.array([pixel[0], pixel[1], 1.0]))
    R, o = T_world_camera[:3, :3], T_world_camera[:3, 3]
    ray = R @ ray_cam
    if abs(ray[2]) < 1e-9:
        raise ValueError("the camera ray is parallel to the plane")
    s = (plane_z_m - o[2]) / ray[2]
    if s <= 0:
        raise ValueError("the plane is behind the camera")
    return o + s * ray
