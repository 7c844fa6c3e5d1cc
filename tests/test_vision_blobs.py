"""Colour-blob detection and pixel → floor conversion on synthetic images with known answers."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from vision.colour_blobs import HsvRange, detect_blobs, pixel_to_plane


def test_counts_and_centres_of_synthetic_blobs() -> None:
    img = np.full((400, 500, 3), 235, np.uint8)
    colour = (35, 60, 110)  # BGR of a meatball brown
    centres = [(100, 120), (300, 200), (420, 330)]
    for c in centres:
        cv2.circle(img, c, 18, colour, -1)
    cv2.circle(img, (250, 50), 2, colour, -1)  # noise: below the area threshold
    blobs = detect_blobs(img, HsvRange.around_rgb((110, 60, 35)), min_area_px=50)
    assert len(blobs) == 3
    found = sorted(b.centre_px for b in blobs)
    for (fx, fy), (cx, cy) in zip(found, sorted(centres), strict=True):
        assert abs(fx - cx) < 1.0 and abs(fy - cy) < 1.0


def test_long_axis_of_an_elongated_blob() -> None:
    img = np.full((300, 300, 3), 240, np.uint8)
    box = cv2.boxPoints(((150, 150), (120, 30), 30.0)).astype(np.int32)
    cv2.fillPoly(img, [box], (30, 120, 235))
    (b,) = detect_blobs(img, HsvRange.around_rgb((235, 120, 30)))
    assert b.length_px / b.width_px > 3
    angle = math.degrees(b.angle_rad) % 180
    assert angle == pytest.approx(30.0, abs=2.0)


def test_pixel_to_plane_inverts_the_projection() -> None:
    K = np.array([[400.0, 0, 320], [0, 400.0, 240], [0, 0, 1]])
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # looking straight down
    T[:3, 3] = [0.5, -0.2, 0.30]
    point = np.array([0.53, -0.18, 0.02])
    pc = np.linalg.inv(T) @ np.r_[point, 1.0]
    uv = (K @ pc[:3])[:2] / pc[2]
    np.testing.assert_allclose(pixel_to_plane((uv[0], uv[1]), K, T, 0.02), point, atol=1e-9)


def test_rejects_a_non_image() -> None:
    with pytest.raises(ValueError, match="uint8"):
        detect_blobs(np.zeros((10, 10), np.float32), HsvRange((0, 0, 0), (10, 255, 255)))
