"""The ESP32 camera backend against an MJPEG-over-HTTP server on 127.0.0.1, and the
chessboard calibration on synthetic views with known intrinsics."""

from __future__ import annotations

import time
from pathlib import Path

import cv2
import numpy as np
import pytest

from scoopcell.devices.errors import DeviceNotConnectedError
from scoopcell.devices.esp32_camera import Esp32Camera, Esp32CameraConfig, StaleFrame
from scoopcell.vision.calibration import Calibration, calibrate
from tests.peers.mjpeg_server import MjpegServer


def _wait(cond, timeout_s: float = 10.0) -> bool:
    end = time.monotonic() + timeout_s
    while time.monotonic() < end:
        if cond():
            return True
        time.sleep(0.02)
    return cond()


def test_reads_newest_frames_and_survives_a_dropped_stream() -> None:
    server = MjpegServer(fps=40)
    port = server.port
    cam = Esp32Camera(
        Esp32CameraConfig(url=server.url, stale_after_s=0.5, reconnect_min_s=0.05, reconnect_max_s=0.5)
    )
    with pytest.raises(DeviceNotConnectedError):
        cam.read()
    with cam:
        assert _wait(lambda: cam.frame_age_s() is not None)
        f1 = cam.read()
        assert f1.image_bgr.shape == (240, 320, 3)
        time.sleep(0.3)
        f2 = cam.read()
        assert f2.seq > f1.seq and f2.stamp_s > f1.stamp_s  # only the newest is kept
        assert cam.frame_age_s() < 0.2
        assert cam.health() is None
        server.stop()  # the stream drops
        assert _wait(lambda: (cam.frame_age_s() or 0) > 0.6)
        with pytest.raises(StaleFrame, match="old"):
            cam.read()
        assert "no fresh frame" in (cam.health() or "")  # what the node's health topic says
        server = MjpegServer(port=port, fps=40)  # and comes back
        assert _wait(lambda: (cam.frame_age_s() or 9) < 0.2, 15.0)
        assert cam.read().seq > f2.seq
        assert cam.reconnects >= 1
    server.stop()


def _board_image(K: np.ndarray, rvec, tvec, board=(9, 6), square=0.025, size=(640, 480)) -> np.ndarray:
    """Render a chessboard seen by a pinhole camera K (no distortion) by warping a flat board."""
    cols, rows = board[0] + 1, board[1] + 1
    px = 40
    flat = np.full(((rows + 2) * px, (cols + 2) * px), 255, np.uint8)
    for r in range(rows):
        for c in range(cols):
            if (r + c) % 2 == 0:
                flat[(r + 1) * px : (r + 2) * px, (c + 1) * px : (c + 2) * px] = 0
    # Board plane corners in metres (origin at the first inner corner).
    m = square / px
    corners_px = np.array(
        [[0, 0], [flat.shape[1], 0], [flat.shape[1], flat.shape[0]], [0, flat.shape[0]]], np.float32
    )
    corners_m = np.array([[(x - 2 * px) * m, (y - 2 * px) * m, 0.0] for x, y in corners_px], np.float32)
    proj, _ = cv2.projectPoints(corners_m, rvec, tvec, K, None)
    H = cv2.getPerspectiveTransform(corners_px, proj.reshape(-1, 2).astype(np.float32))
    img = cv2.warpPerspective(flat, H, size, borderValue=180)
    return cv2.cvtColor(img, cv2.COLOR_GRAY2BGR)


def test_calibration_recovers_known_intrinsics(tmp_path: Path) -> None:
    K = np.array([[610.0, 0, 322.0], [0, 610.0, 238.0], [0, 0, 1]])
    rng = np.random.default_rng(0)
    images = []
    for _ in range(12):
        rvec = rng.uniform(-0.35, 0.35, 3)
        tvec = np.array([rng.uniform(-0.12, -0.05), rng.uniform(-0.08, -0.03), rng.uniform(0.35, 0.5)])
        images.append(_board_image(K, rvec, tvec))
    cal = calibrate(images, (9, 6), 0.025)
    assert cal.views >= 8 and cal.rms_px < 1.0
    assert cal.fx_px == pytest.approx(610.0, rel=0.03) and cal.cx_px == pytest.approx(322.0, abs=8)
    cal.save(tmp_path / "cal.json")
    assert Calibration.load(tmp_path / "cal.json") == cal
    with pytest.raises(ValueError, match="found in 0 images"):
        calibrate([np.full((480, 640, 3), 128, np.uint8)] * 6, (9, 6), 0.025)


def test_calibrate_command_writes_a_file_the_camera_uses(tmp_path: Path) -> None:
    import json

    from tests.conftest import run_cli

    K = np.array([[600.0, 0, 320.0], [0, 600.0, 240.0], [0, 0, 1]])
    rng = np.random.default_rng(1)
    folder = tmp_path / "views"
    folder.mkdir()
    for i in range(10):
        img = _board_image(K, rng.uniform(-0.3, 0.3, 3), np.array([-0.1, -0.06, rng.uniform(0.35, 0.5)]))
        cv2.imwrite(str(folder / f"v{i:02d}.png"), img)
    out = tmp_path / "cal.json"
    r = run_cli("calibrate", "camera", "--images", str(folder), "--out", str(out), "--json")
    assert r.returncode == 0, r.stderr
    assert json.loads(r.stdout)["fx_px"] == pytest.approx(600.0, rel=0.03)
    cam = Esp32Camera(Esp32CameraConfig(url="http://127.0.0.1:9/none", calibration_file=out))
    assert cam.intrinsics().fx_px == pytest.approx(600.0, rel=0.03)
    r = run_cli("calibrate", "camera", "--images", str(tmp_path / "nope"), "--out", str(out))
    assert r.returncode == 2 and "not a folder" in r.stderr
