"""Food detection in a container seen from above, step for step as thesis ch. 8.2.2:

1. HSV conversion and background removal by thresholding (the container floor's colour range);
2. a 7×7 Gaussian blur against noise, then Canny edges;
3. contours, their convex hulls, and an area threshold that drops noise;
4. each object's minimum bounding box by PCA of its pixels;
5. pixel → metre conversion from the camera intrinsics and the camera's height above the floor.

Two things the thesis leaves implicit: the lens distortion of a calibrated camera is applied to
the points each item is measured by (its centre, the ends of its axes, its outline), not to the
image; and the floor is examined at the resolution the decision needs (about 1 mm per pixel,
``DetectionSettings.target_m_per_px``), not at the camera's full resolution.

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
    # The floor is shrunk by a whole factor while a pixel stays at or below this size on it (m).
    target_m_per_px: float = 1.0e-3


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
    # The area of the item's own pixels inside the outline (None: not measured): the outline
    # is their convex hull, which also spans the gaps between items lying close together.
    own_area_m2: float | None = None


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
    """The region of the frame over the container's inner floor, shrunk by ``scale``: its
    offset in the frame (px), the camera matrix of the full frame (px) and its distortion
    (OpenCV's coefficients, None for a pinhole), and the view."""

    u_off: int
    v_off: int
    scale: int
    K: np.ndarray
    distortion: np.ndarray | None
    view: ContainerView

    @property
    def m_per_px(self) -> float:
        """Metres on the floor per pixel of the shrunk crop (at the floor's depth)."""
        return self.scale * self.view.camera_height_m / float(self.K[0, 0])

    def to_ideal_px(self, pts: np.ndarray) -> np.ndarray:
        """Crop pixels (N×2, x right, y down) → the pinhole pixels of the full frame: the
        shrink and the offset undone, then the lens distortion removed."""
        full = np.asarray(
            (pts + 0.5) * self.scale - 0.5 + np.array([self.u_off, self.v_off], float), dtype=float
        )
        if self.distortion is None:
            return full
        ideal = cv2.undistortPoints(full.reshape(-1, 1, 2), self.K, self.distortion, P=self.K)
        return np.asarray(ideal, dtype=float).reshape(-1, 2)

    def to_floor_m(self, ideal_px: np.ndarray) -> np.ndarray:
        """Pinhole pixels (N×2) → points on the floor (N×2, m) relative to its centre."""
        fx, fy, cx, cy = self.K[0, 0], self.K[1, 1], self.K[0, 2], self.K[1, 2]
        h, (ox, oy) = self.view.camera_height_m, self.view.camera_offset_m
        return np.column_stack([(ideal_px[:, 0] - cx) * h / fx + ox, (ideal_px[:, 1] - cy) * h / fy + oy])


def _distorted_px(ideal_px: np.ndarray, K: np.ndarray, distortion: np.ndarray | None) -> np.ndarray:
    """Pinhole pixels (N×2) → where the lens puts them in the image."""
    if distortion is None:
        return ideal_px
    rays = np.column_stack([(ideal_px - K[:2, 2]) / np.diag(K)[:2], np.ones(len(ideal_px))])
    px, _ = cv2.projectPoints(rays, np.zeros(3), np.zeros(3), K, distortion)
    return px.reshape(-1, 2)


def _floor_crop(
    image_bgr: np.ndarray,
    K: np.ndarray,
    view: ContainerView,
    distortion: np.ndarray | None,
    target_m_per_px: float,
) -> tuple[np.ndarray, _FloorCrop] | None:
    """Only the container's inner floor counts: its walls and whatever lies beyond are not
    food. The crop of the frame over it (the box around its distorted outline), shrunk by the
    largest whole factor that keeps a pixel at most ``target_m_per_px`` on the floor; None
    when it is under 3 px across."""
    fx, fy, cx, cy = float(K[0, 0]), float(K[1, 1]), float(K[0, 2]), float(K[1, 2])
    h = view.camera_height_m
    hx, hy = view.half_size_m
    ox, oy = view.camera_offset_m
    t = np.linspace(-1.0, 1.0, 9)
    edge = np.concatenate(
        [np.column_stack([t * hx, np.full(9, s * hy)]) for s in (-1, 1)]
        + [np.column_stack([np.full(9, s * hx), t * hy]) for s in (-1, 1)]
    )
    ideal = np.column_stack([cx + (edge[:, 0] - ox) * fx / h, cy + (edge[:, 1] - oy) * fy / h])
    px = _distorted_px(ideal, K, distortion)
    H_img, W_img = image_bgr.shape[:2]
    u_off = min(max(math.ceil(px[:, 0].min()), 0), W_img)
    u_end = min(max(int(px[:, 0].max()), u_off), W_img)
    v_off = min(max(math.ceil(px[:, 1].min()), 0), H_img)
    v_end = min(max(int(px[:, 1].max()), v_off), H_img)
    if u_end - u_off < 3 or v_end - v_off < 3:
        return None
    crop = image_bgr[v_off:v_end, u_off:u_end]
    scale = max(1, int(target_m_per_px * fx / h))
    if scale > 1 and min(crop.shape[:2]) // scale >= 3:
        # Bilinear: a tenth of INTER_AREA's time at factors other than 2; the blur that
        # follows takes out the noise a pixel average would have.
        size = (crop.shape[1] // scale, crop.shape[0] // scale)
        crop = cv2.resize(crop, size, interpolation=cv2.INTER_LINEAR)
    else:
        scale = 1
    return crop, _FloorCrop(u_off, v_off, scale, K, distortion, view)


def _closed_edges(crop: np.ndarray, fg: np.ndarray, s: DetectionSettings) -> np.ndarray:
    """Step 2: blur the masked image, Canny edges; close small gaps in the outlines. The
    foreground mask's own edges are added: with the background removed to black, a dark item
    (a blueberry, a purple olive) differs from it by too little grey for Canny alone."""
    gray = cv2.cvtColor(cv2.bitwise_and(crop, crop, mask=fg), cv2.COLOR_BGR2GRAY)
    k = s.blur_kernel_px
    edges = cv2.bitwise_or(
        cv2.Canny(cv2.GaussianBlur(gray, (k, k), 0), s.canny_low, s.canny_high),
        cv2.Canny(cv2.GaussianBlur(fg, (k, k), 0), s.canny_low, s.canny_high),
    )
    return cv2.morphologyEx(edges, cv2.MORPH_CLOSE, np.ones((s.close_kernel_px, s.close_kernel_px), np.uint8))


def _measure(hull: np.ndarray, area_px: float, fg: np.ndarray, f: _FloorCrop) -> FoodDetection | None:
    """Steps 4 and 5 for one hull: PCA of the object's own (foreground) pixels inside it (their
    central moments) gives the axes of its minimum box (the edge outline itself lies a pixel or two outside the
    object); its centre, the ends of its axes and its outline go through the lens model to
    pinhole pixels and onto the floor plane (m, relative to the container centre). None for an
    item whose centre is not over the floor."""
    bx, by, bw, bh = cv2.boundingRect(hull)  # work in the hull's box, not the whole frame
    blob = np.zeros((bh, bw), np.uint8)
    cv2.fillConvexPoly(blob, hull - np.array([bx, by]), 255)
    own = cv2.bitwise_and(blob, fg[by : by + bh, bx : bx + bw])
    m = cv2.moments(own, binaryImage=True)  # the pixels' centroid and covariance, in C
    if m["m00"] < 3:
        return None
    cx, cy = m["m10"] / m["m00"], m["m01"] / m["m00"]
    theta = 0.5 * math.atan2(2.0 * m["mu11"], m["mu20"] - m["mu02"])  # the principal axis
    major = np.array([math.cos(theta), math.sin(theta)])
    minor = np.array([-major[1], major[0]])
    ys, xs = np.nonzero(own)
    dx, dy = xs - cx, ys - cy
    half_l = (float(np.ptp(dx * major[0] + dy * major[1])) + 1.0) / 2  # + 1: pixel centres to edges
    half_w = (float(np.ptp(dx * minor[0] + dy * minor[1])) + 1.0) / 2
    centre = np.array([cx + bx, cy + by])
    # Outline: the blob's pixel box corners around each hull vertex, for the wall distance.
    outline = (
        hull.reshape(-1, 2)[:, None, :] + np.array([[-0.5, -0.5], [0.5, -0.5], [-0.5, 0.5], [0.5, 0.5]])
    ).reshape(-1, 2)
    key = np.vstack(
        [
            centre,
            centre + half_l * major,
            centre - half_l * major,
            centre + half_w * minor,
            centre - half_w * minor,
            outline,
        ]
    )
    ideal = f.to_ideal_px(key)
    on_floor = f.to_floor_m(ideal)
    (x_m, y_m), ends = on_floor[0], on_floor[1:5]
    hx, hy = f.view.half_size_m
    if abs(x_m) > hx or abs(y_m) > hy:
        return None  # seen through the crop's corner: beyond the floor's edge
    axis = ends[0] - ends[1]
    angle = math.atan2(axis[1], axis[0])
    angle = (angle + math.pi / 2) % math.pi - math.pi / 2  # an axis: within ±90°
    # Distance from the item's outermost points to the nearest of the four walls.
    lo, hi = on_floor[5:].min(axis=0), on_floor[5:].max(axis=0)
    wall = min(hx - hi[0], lo[0] + hx, hy - hi[1], lo[1] + hy)
    m_per_px = f.m_per_px
    return FoodDetection(
        centre_px=(float(ideal[0, 0]), float(ideal[0, 1])),
        centre_m=(float(x_m), float(y_m)),
        length_m=float(np.linalg.norm(axis)),
        width_m=float(np.linalg.norm(ends[2] - ends[3])),
        angle_rad=float(angle),
        wall_distance_m=float(wall),
        area_m2=area_px * m_per_px * m_per_px,
        own_area_m2=float(m["m00"]) * m_per_px * m_per_px,
    )


def detect_food(
    image_bgr: np.ndarray,
    K: np.ndarray,
    view: ContainerView,
    floor: HsvRange,
    settings: DetectionSettings | None = None,
    distortion: tuple[float, ...] | None = None,
) -> list[FoodDetection]:
    """Every food item in the image, largest first (positions in the container's frame, m;
    ``centre_px`` in pinhole pixels of the full frame, the lens ``distortion`` — OpenCV's
    coefficients, k1 k2 p1 p2 k3 — removed)."""
    s = settings or DetectionSettings()
    if image_bgr.ndim != 3 or image_bgr.shape[2] != 3 or image_bgr.dtype != np.uint8:
        raise ValueError(
            f"expected an H×W×3 uint8 BGR image, got shape {image_bgr.shape} dtype {image_bgr.dtype}"
        )
    dist = np.asarray(distortion, float) if distortion is not None and any(distortion) else None
    cropped = _floor_crop(image_bgr, np.asarray(K, float), view, dist, s.target_m_per_px)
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
