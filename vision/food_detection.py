"""Food detection in a container seen from above, step for step as thesis ch. 8.2.2:

1. HSV conversion and background removal by thresholding (the container floor's colour range);
2. a 7×7 Gaussian blur against noise, then Canny edges;
3. contours, their convex hulls, and an area threshold that drops noise;
4. each object's minimum bounding box by PCA of its pixels;
5. pixel → metre conversion from the camera intrinsics and the camera's height above the floor.

The result is how many items there are and, for each, its centre, size and orientation
relative to the container centre and its distance to the nearest wall. Frames: the image has
OpenCV axes; the container frame ``C`` has its origin at the floor centre, x and y along the
image's x and y (the camera looks straight down, as the palm camera does when scanning).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cv2
import numpy as np

from scoopcell.vision.hsv import HsvRange


@dataclass(frozen=True)
class DetectionSettings:
    """Tunables of the pipeline (the thesis's empirical thresholds)."""

    blur_kernel_px: int = 7
    canny_low: int = 40
    canny_high: int = 120
    min_area_m2: float = 1.5e-4  # 1.5 cm²: smaller blobs are noise
    close_kernel_px: int = 5


@dataclass(frozen=True)
class FoodDetection:
    """One detected item, in the container frame (m, rad)."""

    centre_px: tuple[float, float]
    centre_m: tuple[float, float]
    length_m: float
    width_m: float
    angle_rad: float
    wall_distance_m: float
    area_m2: float


@dataclass(frozen=True)
class ContainerView:
    """Where the container is in the picture: the camera's height above the floor (m), the
    container's inner half sizes (m) and the camera's offset from the floor centre (m)."""

    camera_height_m: float
    half_size_m: tuple[float, float]
    camera_offset_m: tuple[float, float] = (0.0, 0.0)


def foreground_mask(image_bgr: np.ndarray, floor: HsvRange) -> np.ndarray:
    """Step 1: pixels that are not container floor (uint8 mask, 255 = foreground)."""
    hsv = cv2.cvtColor(image_bgr, cv2.COLOR_BGR2HSV)
    background = cv2.inRange(hsv, np.array(floor.low, np.uint8), np.array(floor.high, np.uint8))
    return cv2.bitwise_not(background)


@dataclass(frozen=True)
class _FloorCrop:
    """The region of the frame over the container's inner floor: its offset in the frame
    (px), the pinhole intrinsics in the crop's pixels, the camera height (m) and the view."""

    u_off: int
    v_off: int
    fx: float
    fy: float
    cx: float
    cy: float
    view: ContainerView

    @property
    def m_per_px(self) -> float:
        """Metres on the floor per pixel (at the floor's depth)."""
        return self.view.camera_height_m / self.fx


def _floor_crop(
    image_bgr: np.ndarray, K: np.ndarray, view: ContainerView
) -> tuple[np.ndarray, _FloorCrop] | None:
    """Only the container's inner floor counts: its walls and whatever lies beyond are not
    food. The crop of the frame over it, or None when it is under 3 px across."""
    fx, fy, cx, cy = float(K[0, 0]), float(K[1, 1]), float(K[0, 2]), float(K[1, 2])
    h = view.camera_height_m
    hx, hy = view.half_size_m
    ox, oy = view.camera_offset_m
    H_img, W_img = image_bgr.shape[:2]
    u_off = min(max(math.ceil(cx + (-hx - ox) * fx / h), 0), W_img)
    u_end = min(max(int(cx + (hx - ox) * fx / h), u_off), W_img)
    v_off = min(max(math.ceil(cy + (-hy - oy) * fy / h), 0), H_img)
    v_end = min(max(int(cy + (hy - oy) * fy / h), v_off), H_img)
    if u_end - u_off < 3 or v_end - v_off < 3:
        return None
    crop = image_bgr[v_off:v_end, u_off:u_end]
    return crop, _FloorCrop(u_off, v_off, fx, fy, cx - u_off, cy - v_off, view)


def _closed_edges(crop: np.ndarray, fg: np.ndarray, s: DetectionSettings) -> np.ndarray:
    """Step 2: blur the masked image, Canny edges; close small gaps in the outlines."""
    gray = cv2.cvtColor(cv2.bitwise_and(crop, crop, mask=fg), cv2.COLOR_BGR2GRAY)
    k = s.blur_kernel_px
    blurred = cv2.GaussianBlur(gray, (k, k), 0)
    edges = cv2.Canny(blurred, s.canny_low, s.canny_high)
    return cv2.morphologyEx(edges, cv2.MORPH_CLOSE, np.ones((s.close_kernel_px, s.close_kernel_px), np.uint8))


def _measure(hull: np.ndarray, area_px: float, fg: np.ndarray, f: _FloorCrop) -> FoodDetection | None:
    """Steps 4 and 5 for one hull: PCA of the object's own (foreground) pixels inside it gives
    the axes of its minimum box (the edge outline itself lies a pixel or two outside the
    object); pixels → metres on the floor plane, relative to the container centre."""
    bx, by, bw, bh = cv2.boundingRect(hull)  # work in the hull's box, not the whole frame
    blob = np.zeros((bh, bw), np.uint8)
    cv2.fillConvexPoly(blob, hull - np.array([bx, by]), 255)
    ys, xs = np.nonzero(cv2.bitwise_and(blob, fg[by : by + bh, bx : bx + bw]))
    if len(xs) < 3:
        return None
    xs, ys = xs + bx, ys + by
    pts = np.column_stack([xs, ys]).astype(float)
    centre = pts.mean(axis=0)
    _, vecs = np.linalg.eigh(np.cov((pts - centre).T))
    major, minor = vecs[:, 1], vecs[:, 0]
    length_px = float(np.ptp((pts - centre) @ major)) + 1.0  # + 1: pixel centres to edges
    width_px = float(np.ptp((pts - centre) @ minor)) + 1.0
    h, (hx, hy), (ox, oy) = f.view.camera_height_m, f.view.half_size_m, f.view.camera_offset_m
    x_m = (centre[0] - f.cx) * h / f.fx + ox
    y_m = (centre[1] - f.cy) * h / f.fy + oy
    angle = math.atan2(major[1], major[0])
    angle = (angle + math.pi / 2) % math.pi - math.pi / 2  # an axis: within ±90°
    # Distance from the item's outermost pixels to the nearest of the four walls.
    x_lo, x_hi = (xs.min() - 0.5 - f.cx) * h / f.fx + ox, (xs.max() + 0.5 - f.cx) * h / f.fx + ox
    y_lo, y_hi = (ys.min() - 0.5 - f.cy) * h / f.fy + oy, (ys.max() + 0.5 - f.cy) * h / f.fy + oy
    wall = min(hx - x_hi, x_lo + hx, hy - y_hi, y_lo + hy)
    m_per_px = f.m_per_px
    return FoodDetection(
        centre_px=(float(centre[0] + f.u_off), float(centre[1] + f.v_off)),
        centre_m=(float(x_m), float(y_m)),
        length_m=length_px * m_per_px,
        width_m=width_px * m_per_px,
        angle_rad=float(angle),
        wall_distance_m=float(wall),
        area_m2=area_px * m_per_px * m_per_px,
    )


def detect_food(
    image_bgr: np.ndarray,
    K: np.ndarray,
    view: ContainerView,
    floor: HsvRange,
    settings: DetectionSettings | None = None,
) -> list[FoodDetection]:
    """Every food item in the image, largest first (positions in the container's frame, m)."""
    s = settings or DetectionSettings()
    if image_bgr.ndim != 3 or image_bgr.shape[2] != 3 or image_bgr.dtype != np.uint8:
        raise ValueError(
            f"expected an H×W×3 uint8 BGR image, got shape {image_bgr.shape} dtype {image_bgr.dtype}"
        )
    cropped = _floor_crop(image_bgr, K, view)
    if cropped is None:
        return []
    crop, frame = cropped
    fg = foreground_mask(crop, floor)
    edges = _closed_edges(crop, fg, s)
    # Step 3: contours → convex hulls → area threshold.
    contours, _ = cv2.findContours(edges, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_NONE)
    min_area_px = s.min_area_m2 / (frame.m_per_px * frame.m_per_px)
    out = []
    for c in contours:
        hull = cv2.convexHull(c)
        area_px = float(cv2.contourArea(hull))
        if area_px < min_area_px:
            continue
        found = _measure(hull, area_px, fg, frame)
        if found is not None:
            out.append(found)
    return sorted(out, key=lambda d: -d.area_m2)
