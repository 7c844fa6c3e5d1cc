"""Pixel → floor-plane rays, and background colour ranges."""

from __future__ import annotations

import cv2
import numpy as np

from scoopcell.vision.hsv import HsvRange
from scoopcell.vision.projection import pixel_to_plane


def test_pixel_to_plane_inverts_the_projection() -> None:
    K = np.array([[400.0, 0, 320], [0, 400.0, 240], [0, 0, 1]])
    T = np.eye(4)
    T[:3, :3] = np.diag([1.0, -1.0, -1.0])  # looking straight down
    T[:3, 3] = [0.5, -0.2, 0.30]
    point = np.array([0.53, -0.18, 0.02])
    pc = np.linalg.inv(T) @ np.r_[point, 1.0]
    uv = (K @ pc[:3])[:2] / pc[2]
    np.testing.assert_allclose(pixel_to_plane((uv[0], uv[1]), K, T, 0.02), point, atol=1e-9)


def test_surface_range_keeps_a_lit_floor_and_its_shade_but_not_food() -> None:
    white = HsvRange.for_surface((0.95, 0.95, 0.95))
    pixels = np.array([[[242, 242, 242], [150, 150, 150], [35, 60, 110], [90, 160, 205]]], np.uint8)  # BGR
    hsv = cv2.cvtColor(pixels, cv2.COLOR_BGR2HSV)
    inside = cv2.inRange(hsv, np.array(white.low, np.uint8), np.array(white.high, np.uint8))[0]
    assert inside.tolist() == [255, 255, 0, 0]  # floor, shaded wall: background; meatball, cookie: not
