"""Scanning a source container with the palm camera: the ch. 8.2.2 detections, lifted into the
world frame with what a pick needs (centre on the floor, long-axis yaw, nearest wall)."""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

from scoopcell.devices.interfaces import Camera
from scoopcell.vision.floor_view import FloorView, look_down_at_floor
from scoopcell.vision.food_detection import ContainerView, FoodDetection, detect_food
from scoopcell.vision.hsv import HsvRange
from scoopcell.vision.projection import pixel_to_plane


@dataclass(frozen=True)
class SourceContainer:
    """A source container as the pick skills see it, in the world frame (m, rad): its floor
    centre and height, inner half sizes along its long and short sides, the yaw of its long
    side, its floor colour (0..1), its wall height, and for one under a shelf board the
    board's underside and the way in."""

    name: str
    centre_xy_m: tuple[float, float]
    floor_z_m: float
    half_size_m: tuple[float, float]
    long_axis_yaw_rad: float
    floor_rgb: tuple[float, float, float]
    wall_height_m: float
    roof_z_m: float | None = None
    reach_in_xy: tuple[float, float] = (0.0, 0.0)
    roof_edge_in_m: float = 0.0

    @property
    def roofed(self) -> bool:
        """Whether a board over the container (its underside at ``roof_z_m``, world z) keeps the
        tool from looking down into it: it is reached from its open side, tilted in along
        ``reach_in_xy`` (world, unit, from the open side inward); the board's front edge lies
        ``roof_edge_in_m`` along it from the floor's centre (negative: before the centre)."""
        return self.roof_z_m is not None

    def to_world_dir(self, v_local: np.ndarray) -> np.ndarray:
        """A container-frame direction (x along the long side) in the world frame."""
        c, s = math.cos(self.long_axis_yaw_rad), math.sin(self.long_axis_yaw_rad)
        return np.array([c * v_local[0] - s * v_local[1], s * v_local[0] + c * v_local[1], 0.0])


@dataclass(frozen=True, eq=False)
class Sighting:
    """One item seen in the source: its centre on the floor (world, m), the world yaw of its
    long axis (None when it is round), its size (m), its distance to the nearest wall (m) and
    that wall's inward normal (world, unit)."""

    centre_m: np.ndarray
    long_axis_yaw_rad: float | None
    length_m: float
    width_m: float
    wall_distance_m: float
    wall_normal_in: np.ndarray
    detection: FoodDetection


def _nearest_wall(xy_m: tuple[float, float], half_size_m: tuple[float, float]) -> tuple[np.ndarray, float]:
    """The inward normal of the wall nearest a point of a box container's floor (in the frame
    the point is given in, centred on the floor) and the point's distance to that wall (m)."""
    hx, hy = half_size_m
    x, y = xy_m
    gaps = {(-1.0, 0.0): hx - x, (1.0, 0.0): x + hx, (0.0, -1.0): hy - y, (0.0, 1.0): y + hy}
    n = min(gaps, key=gaps.__getitem__)
    return np.array(n), float(gaps[n])


def _nearest_wall_normal(d: FoodDetection, half_size_m: tuple[float, float]) -> np.ndarray:
    """Inward normal (container frame, as seen by the camera) of the wall nearest the item."""
    return _nearest_wall(d.centre_m, half_size_m)[0]


def top_face_area_m2(
    d: FoodDetection, camera_height_m: float, nadir_m: tuple[float, float], item_height_m: float
) -> float:
    """The area (m²) of the top face of what ``d``'s outline holds. The outline is measured on
    the floor plane, ``camera_height_m`` below the camera, whose nadir is at ``nadir_m`` (the
    detection's frame). An item ``item_height_m`` tall shows there as its top face magnified by
    s = H/(H − h) (it is nearer the camera), plus the strip of its side that faces the camera,
    as wide as the top face's shift away from the nadir, r·(s − 1): a tall or thin item off
    the nadir looks like more than one."""
    H, h = camera_height_m, item_height_m
    if h <= 0.0 or h >= 0.5 * H:
        return d.area_m2
    s = H / (H - h)
    r = np.subtract(d.centre_m, nadir_m)
    r_meas = float(np.hypot(r[0], r[1]))
    strip_m2 = 0.0
    if r_meas > 1e-6:
        across = np.array([-r[1], r[0]]) / r_meas  # perpendicular to the way to the nadir
        major = np.array([math.cos(d.angle_rad), math.sin(d.angle_rad)])
        minor = np.array([-major[1], major[0]])
        extent_m = d.length_m * abs(float(major @ across)) + d.width_m * abs(float(minor @ across))
        # The outline's centre lies between the item's base and its shifted top face.
        shift_m = r_meas * 2.0 / (1.0 + s) * (s - 1.0)
        strip_m2 = shift_m * extent_m * (1.0 + s) / (2.0 * s)
    return max(d.area_m2 - strip_m2, 0.5 * d.area_m2) / (s * s)


def seen_as_top_faces(
    d: FoodDetection, camera_height_m: float, nadir_m: tuple[float, float], item_height_m: float
) -> FoodDetection:
    """``d`` with its outline's area and its own pixels' area as the top faces they hold
    (``top_face_area_m2``; the side strip the camera sees is foreground too)."""
    top = top_face_area_m2(d, camera_height_m, nadir_m, item_height_m)
    if d.own_area_m2 is None or d.area_m2 <= 0.0:
        return replace(d, area_m2=top)
    return replace(d, area_m2=top, own_area_m2=d.own_area_m2 * top / d.area_m2)


def scan_source(
    camera: Camera,
    T_world_tcp: np.ndarray,
    T_tcp_camera: np.ndarray,
    source: SourceContainer,
    item_height_m: float,
    elongation_ratio: float = 1.6,
) -> list[Sighting]:
    """Read one frame and return every item on the source's floor. A camera that does not
    look straight down with its x axis along the container's long side (one reaching in
    under a shelf board) has its picture re-sampled to that view first
    (``look_down_at_floor``). Each sighting's detection carries the area of the top faces its
    outline holds (``top_face_area_m2``), what the item counts compare with one item's."""
    frame = camera.read()
    centre_w = np.array([*source.centre_xy_m, source.floor_z_m])
    fill = tuple(round(255 * v) for v in reversed(source.floor_rgb))
    seen = look_down_at_floor(
        FloorView(
            frame.image_bgr,
            frame.intrinsics.matrix(),
            T_world_tcp @ T_tcp_camera,
            np.asarray(frame.intrinsics.distortion, dtype=float),
        ),
        centre_w,
        source.half_size_m,
        source.long_axis_yaw_rad,
        (fill[0], fill[1], fill[2]),
    )
    T_wc = seen.T_world_camera
    offset = (T_wc[:3, :3].T @ (T_wc[:3, 3] - centre_w))[:2]
    view = ContainerView(
        camera_height_m=float(T_wc[2, 3] - source.floor_z_m),
        half_size_m=source.half_size_m,
        camera_offset_m=(float(offset[0]), float(offset[1])),
    )
    K = seen.K
    found = detect_food(
        seen.image_bgr,
        K,
        view,
        HsvRange.for_surface(source.floor_rgb),
        distortion=None if seen.distortion is None else tuple(float(v) for v in seen.distortion),
    )
    out = []
    for d in found:
        d = seen_as_top_faces(d, view.camera_height_m, view.camera_offset_m, item_height_m)
        centre = pixel_to_plane(d.centre_px, K, T_wc, source.floor_z_m + item_height_m / 2)
        long_yaw = None
        if d.width_m > 0 and d.length_m / d.width_m > elongation_ratio:
            d_world = T_wc[:3, :3] @ np.array([math.cos(d.angle_rad), math.sin(d.angle_rad), 0.0])
            long_yaw = math.atan2(d_world[1], d_world[0])
        n_cam = _nearest_wall_normal(d, source.half_size_m)
        n_world = T_wc[:3, :3] @ np.array([n_cam[0], n_cam[1], 0.0])
        n_world[2] = 0.0
        out.append(
            Sighting(
                centre_m=centre,
                long_axis_yaw_rad=long_yaw,
                length_m=d.length_m,
                width_m=d.width_m,
                wall_distance_m=d.wall_distance_m,
                wall_normal_in=n_world / np.linalg.norm(n_world),
                detection=d,
            )
        )
    return out


def free_drop_xy_m(
    source: SourceContainer, sightings: list[Sighting], radius_m: float, step_m: float = 0.01
) -> tuple[float, float]:
    """Where to let food go back into ``source`` (world xy, m): the point within ``radius_m`` of
    its centre (where a top grasp still fits) farthest from every item seen there, so that what
    goes back lies alone and not in a pile that is taken whole; the centre when nothing is seen."""
    c = np.asarray(source.centre_xy_m, dtype=float)
    if not sightings:
        return (float(c[0]), float(c[1]))
    r = max(radius_m, 0.0)
    offsets = np.arange(-r, r + 1e-9, step_m) if r > 0 else np.zeros(1)
    grid = np.array([(x, y) for x in offsets for y in offsets if x * x + y * y <= r * r + 1e-12])
    pts = c + np.array([source.to_world_dir(np.array(o))[:2] for o in grid])
    seen = np.array([np.asarray(sg.centre_m[:2], dtype=float) for sg in sightings])
    clearance = np.min(np.linalg.norm(pts[:, None, :] - seen[None, :, :], axis=2), axis=1)
    best = pts[int(np.argmax(clearance))]
    return (float(best[0]), float(best[1]))


def split_pile(
    s: Sighting, k: int, item_long_m: float, item_short_m: float, source: SourceContainer
) -> list[Sighting]:
    """A row of ``k`` touching items seen as one outline, as ``k`` sightings of one item each,
    spaced evenly along the outline's long axis (so that one of them can be taken and the
    others kept out of the scoops); the outline itself when it has no long axis (a compact
    heap) or holds one item."""
    if k < 2 or s.long_axis_yaw_rad is None:
        return [s]
    step = max(s.length_m - item_long_m, 0.0) / (k - 1)
    d = s.detection
    axis_w = np.array([math.cos(s.long_axis_yaw_rad), math.sin(s.long_axis_yaw_rad)])
    axis_c = np.array([math.cos(d.angle_rad), math.sin(d.angle_rad)])
    c0 = np.asarray(source.centre_xy_m, dtype=float)
    cy, sy = math.cos(source.long_axis_yaw_rad), math.sin(source.long_axis_yaw_rad)
    out = []
    for i in range(k):
        t = (i - (k - 1) / 2) * step
        centre = np.asarray(s.centre_m, dtype=float).copy()
        centre[:2] += t * axis_w
        rel = centre[:2] - c0
        local = (cy * rel[0] + sy * rel[1], -sy * rel[0] + cy * rel[1])  # container frame
        n_local, gap_m = _nearest_wall(local, source.half_size_m)
        part = replace(
            d,
            centre_m=(float(d.centre_m[0] + t * axis_c[0]), float(d.centre_m[1] + t * axis_c[1])),
            length_m=item_long_m,
            width_m=item_short_m,
            wall_distance_m=max(gap_m - item_long_m / 2, 0.0),
            area_m2=d.area_m2 / k,
            own_area_m2=None if d.own_area_m2 is None else d.own_area_m2 / k,
        )
        round_item = item_long_m <= 1.6 * item_short_m
        out.append(
            Sighting(
                centre_m=centre,
                long_axis_yaw_rad=None if round_item else s.long_axis_yaw_rad,
                length_m=item_long_m,
                width_m=item_short_m,
                wall_distance_m=part.wall_distance_m,
                wall_normal_in=source.to_world_dir(n_local),
                detection=part,
            )
        )
    return out
