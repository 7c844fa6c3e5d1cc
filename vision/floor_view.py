"""A tilted camera's picture of a container floor, re-sampled as if the camera looked straight
down: the pixel → floor rays of a camera that reaches in from a side (the palm camera under a
shelf board), turned into the top-down view the detection pipeline reads."""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np


@dataclass(frozen=True)
class FloorView:
    """A picture of a floor with the camera that took it: K (pixels), the camera's pose
    ``T_world_camera`` (OpenCV axes: z forward, x right, y down; world, m) and the lens
    distortion still in the picture (None: none)."""

    image_bgr: np.ndarray
    K: np.ndarray
    T_world_camera: np.ndarray
    distortion: np.ndarray | None


def R_world_down(floor_yaw_rad: float) -> np.ndarray:
    """The axes of a camera looking straight down with its x along a floor's long side, whose
    long side has ``floor_yaw_rad`` about world z: the palm camera's axes at a top-down scan."""
    c, s = math.cos(floor_yaw_rad), math.sin(floor_yaw_rad)
    x = np.array([c, s, 0.0])
    z = np.array([0.0, 0.0, -1.0])
    return np.column_stack([x, np.cross(z, x), z])


def look_down_at_floor(
    view: FloorView,
    floor_centre_world_m: np.ndarray,
    floor_half_size_m: tuple[float, float],
    floor_yaw_rad: float,
    fill_bgr: tuple[int, int, int],
    margin_m: float = 0.01,
    max_tilt_rad: float = math.radians(1.0),
) -> FloorView:
    """``view`` as a camera at the same place would see the floor looking straight down with
    its x along the floor's long side: the picture re-sampled through the rotation and the
    lens model (OpenCV's rectification maps), at the focal length that fits the floor
    rectangle (``floor_half_size_m`` about ``floor_centre_world_m``, plus ``margin_m``) into
    the same pixel size. Pixels the camera did not see are ``fill_bgr`` (the floor's colour,
    so that nothing is found there). A camera already looking down within ``max_tilt_rad``
    is returned as it is."""
    R_wc = view.T_world_camera[:3, :3]
    R_wd = R_world_down(floor_yaw_rad)
    R_dc = R_wd.T @ R_wc  # camera axes → the downward camera's axes
    angle = math.acos(float(np.clip((np.trace(R_dc) - 1.0) / 2.0, -1.0, 1.0)))
    if angle <= max_tilt_rad:
        return view
    cam_w = view.T_world_camera[:3, 3]
    height_m = float(cam_w[2] - floor_centre_world_m[2])
    if height_m <= 0.0:
        raise ValueError(f"the camera is {-height_m:.3f} m below the floor it should look down at")
    nadir = (R_wd.T @ (cam_w - floor_centre_world_m))[:2]  # the camera's nadir, floor frame
    h, w = view.image_bgr.shape[:2]
    hx, hy = floor_half_size_m
    f = min(w * height_m / (2.0 * (hx + margin_m)), h * height_m / (2.0 * (hy + margin_m)))
    K_down = np.array(
        [
            [f, 0.0, w / 2.0 + f * nadir[0] / height_m],
            [0.0, f, h / 2.0 + f * nadir[1] / height_m],
            [0.0, 0.0, 1.0],
        ]
    )
    dist = view.distortion if view.distortion is not None else np.zeros(5)
    # initUndistortRectifyMap's R turns the original camera's rays into the new camera's.
    map_x, map_y = cv2.initUndistortRectifyMap(view.K, dist, R_dc, K_down, (w, h), cv2.CV_32FC1)
    image = cv2.remap(
        view.image_bgr, map_x, map_y, cv2.INTER_LINEAR, borderMode=cv2.BORDER_CONSTANT, borderValue=fill_bgr
    )
    T_wd = np.eye(4)
    T_wd[:3, :3] = R_wd
    T_wd[:3, 3] = cam_w
    return FloorView(image, K_down, T_wd, None)
