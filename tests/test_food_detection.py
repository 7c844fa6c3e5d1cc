"""The ch. 8.2.2 detection pipeline on synthetic images with known answers."""

from __future__ import annotations

import math

import cv2
import numpy as np
import pytest

from scoopcell.vision.food_detection import ContainerView, detect_food
from scoopcell.vision.hsv import HsvRange

K = np.array([[500.0, 0, 320.0], [0, 500.0, 256.0], [0, 0, 1]])
H = 0.3  # camera 30 cm above the floor: 0.6 mm per pixel, the whole pan in view
FLOOR = HsvRange((0, 0, 200), (179, 40, 255))  # a white pan
VIEW = ContainerView(camera_height_m=H, half_size_m=(0.15, 0.12))


def _px(x_m: float, y_m: float) -> tuple[int, int]:
    return (round(320 + x_m * 500 / H), round(256 + y_m * 500 / H))


def _scene(items: list[tuple[str, tuple[float, float], float]]) -> np.ndarray:
    img = np.full((512, 640, 3), 235, np.uint8)
    rng = np.random.default_rng(0)
    img = np.clip(img + rng.normal(0, 3, img.shape), 0, 255).astype(np.uint8)  # sensor noise
    for shape, (x, y), angle in items:
        c = _px(x, y)
        if shape == "ball":  # 3 cm meatball
            cv2.circle(img, c, round(0.015 * 500 / H), (35, 60, 110), -1, cv2.LINE_AA)
        else:  # 7 × 2 cm sausage at ``angle``
            box = cv2.boxPoints((c, (0.07 * 500 / H, 0.02 * 500 / H), math.degrees(angle)))
            cv2.fillPoly(img, [box.astype(np.int32)], (70, 90, 190), cv2.LINE_AA)
    return img


def test_counts_centres_sizes_and_orientation() -> None:
    truth = [("ball", (-0.05, 0.03), 0.0), ("ball", (0.04, -0.05), 0.0), ("sausage", (0.06, 0.05), 0.5)]
    found = detect_food(_scene(truth), K, VIEW, FLOOR)
    assert len(found) == 3
    sausage = found[0]  # the largest
    assert sausage.centre_m == pytest.approx((0.06, 0.05), abs=0.002)
    assert sausage.length_m == pytest.approx(0.07, abs=0.004) and sausage.width_m == pytest.approx(
        0.02, abs=0.003
    )
    assert sausage.angle_rad == pytest.approx(0.5, abs=0.03)
    balls = sorted(found[1:], key=lambda d: d.centre_m[0])
    for d, (_, xy, _) in zip(balls, truth[:2], strict=True):
        assert d.centre_m == pytest.approx(xy, abs=0.002)
        assert d.length_m == pytest.approx(0.03, abs=0.003)


def test_distance_to_the_nearest_wall() -> None:
    # A ball 1 cm from the +x wall: centre at 0.15 - 0.01 - 0.015.
    (d,) = detect_food(_scene([("ball", (0.125, 0.0), 0.0)]), K, VIEW, FLOOR)
    assert d.wall_distance_m == pytest.approx(0.01, abs=0.002)


def test_empty_container_and_noise_give_nothing() -> None:
    img = _scene([])
    cv2.circle(img, (100, 100), 3, (35, 60, 110), -1)  # a crumb: below the area threshold
    assert detect_food(img, K, VIEW, FLOOR) == []


def test_on_a_rendered_sim_frame(sim, cell) -> None:
    """Items in the simulated pan, seen by the palm camera: counted exactly, centres within 5 mm."""
    from scoopcell.behaviors.top_down import T_world_tcp_down

    src = cell.container("bin_table")
    fx_, fy_, fz = src.pose.xyz_m
    placed = [
        ("meatball", (fx_ - 0.06, fy_ + 0.03)),
        ("cookie", (fx_ + 0.05, fy_ - 0.04)),
        ("carrot", (fx_ + 0.02, fy_ + 0.05)),
    ]
    items = [sim.world.spawn(n, xy, fz, 0.4) for n, xy in placed]
    sim.world.advance(0.5)
    scan_h = 0.17
    sim.arm.move_to_pose(T_world_tcp_down((fx_, fy_, fz + scan_h), 0.0))
    sim.gripper.open(0.14)
    frame = sim.camera.read()
    cam_h = scan_h - cell.gripper.T_tcp_camera()[2, 3]
    view = ContainerView(
        camera_height_m=cam_h, half_size_m=(src.inner_size_m[0] / 2, src.inner_size_m[1] / 2)
    )
    found = detect_food(
        frame.image_bgr, frame.intrinsics.matrix(), view, HsvRange((0, 0, 150), (179, 60, 255))
    )
    assert len(found) == 3
    # Tool frame = world x, -world y: the image's y axis points along -world y.
    seen = sorted((fx_ + d.centre_m[0], fy_ - d.centre_m[1]) for d in found)
    true = sorted(tuple(sim.world.item_position(i)[:2]) for i in items)
    for (sx, sy), (tx, ty) in zip(seen, true, strict=True):
        # Measured on the floor plane; an item's top is nearer the camera, so allow a few mm.
        assert math.hypot(sx - tx, sy - ty) < 0.006


def test_a_distorted_full_resolution_view_locates_items_within_2_mm() -> None:
    """A 1280×1024 frame through a wide lens with strong barrel distortion (as the ESP32's):
    items drawn where the lens puts them, near the corners where it moves them most. With the
    calibration's coefficients every item is found within 2 mm and its size within 3 mm; read
    as a pinhole, the corner items are off by more than that."""
    K_full = np.array([[1000.0, 0, 640.0], [0, 1000.0, 512.0], [0, 0, 1]])  # 0.3 mm per px at 30 cm
    dist = (-0.32, 0.12, 0.001, -0.0008, -0.02)
    truth = [((0.11, 0.08), 0.015), ((-0.105, 0.075), 0.015), ((0.0, 0.0), 0.015), ((-0.1, -0.08), 0.012)]
    img = np.full((1024, 1280, 3), 235, np.uint8)
    rng = np.random.default_rng(1)
    img = np.clip(img + rng.normal(0, 3, img.shape), 0, 255).astype(np.uint8)
    for (x, y), r in truth:
        a = np.linspace(0, 2 * math.pi, 90, endpoint=False)
        rays = np.column_stack([(x + r * np.cos(a)) / H, (y + r * np.sin(a)) / H, np.ones_like(a)])
        px, _ = cv2.projectPoints(rays, np.zeros(3), np.zeros(3), K_full, np.array(dist))
        cv2.fillPoly(img, [np.round(px.reshape(-1, 2)).astype(np.int32)], (35, 60, 110), cv2.LINE_AA)

    def errors_mm(distortion: tuple[float, ...] | None) -> list[float]:
        found = detect_food(img, K_full, VIEW, FLOOR, distortion=distortion)
        assert len(found) == len(truth)
        out = []
        for xy, r in truth:
            d = min(found, key=lambda f: math.dist(f.centre_m, xy))
            out.append(math.dist(d.centre_m, xy) * 1e3)
            if distortion is not None:
                assert d.length_m == pytest.approx(2 * r, abs=0.003)
                assert d.width_m == pytest.approx(2 * r, abs=0.003)
        return out

    assert max(errors_mm(dist)) < 2.0
    assert max(errors_mm(None)) > 4.0  # the distortion matters here: ignored, the corners are off


def _scan_bin_table(sim, cell) -> list:
    """The palm camera's view of bin_table from the scan height, through the detection."""
    from scoopcell.behaviors.top_down import T_world_tcp_down

    src = cell.container("bin_table")
    fx_, fy_, fz = src.pose.xyz_m
    sim.arm.move_to_pose(T_world_tcp_down((fx_, fy_, fz + 0.17), 0.0))
    sim.gripper.open(0.14)
    frame = sim.camera.read()
    cam_h = 0.17 - cell.gripper.T_tcp_camera()[2, 3]
    view = ContainerView(
        camera_height_m=cam_h, half_size_m=(src.inner_size_m[0] / 2, src.inner_size_m[1] / 2)
    )
    return detect_food(
        frame.image_bgr, frame.intrinsics.matrix(), view, HsvRange((0, 0, 150), (179, 60, 255))
    )


def test_a_dark_item_in_the_rendered_pan_is_found_like_a_bright_one(cell, items, tmp_path) -> None:
    """A dark purple slice (an aubergine, a beetroot) beside a meatball in the simulated pan: with
    the background removed to black, its shaded outline differs from it by too little grey
    for Canny, so the foreground's own edges must find it (before: the scan saw the meatball
    only, and a random menu lost 50 trials as "not detected")."""
    from scoopcell.planners.tray.cell_spec import ItemCatalogue
    from scoopcell.sim_cell.tray.cell import build_sim_cell

    slice_ = {"radius_m": 0.0155, "thickness_m": 0.0044, "edge_radius_m": 0.0009, "colour_rgb": (52, 42, 92)}
    catalogue = ItemCatalogue(items={**items.items, "dark": items.items["cookie"].model_copy(update=slice_)})
    sim = build_sim_cell(cell, catalogue, seed=0, cache_dir=tmp_path / "models")
    try:
        fx_, fy_, fz = cell.container("bin_table").pose.xyz_m
        sim.world.spawn("dark", (fx_ - 0.05, fy_), fz, 0.0)
        sim.world.spawn("meatball", (fx_ + 0.05, fy_), fz, 0.0)
        sim.world.advance(0.5)
        found = _scan_bin_table(sim, cell)
    finally:
        sim.close()
    assert len(found) == 2
    dark_seen = min(found, key=lambda d: d.centre_m[0])
    assert dark_seen.length_m == pytest.approx(0.031, abs=0.004)
