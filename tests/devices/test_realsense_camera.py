"""The RealSense depth-camera driver against librealsense's own software device (recorded and
played back through the real pipeline): depth aligned to the colour camera, in metres by the
device's depth scale, with the colour intrinsics; the aligned cloud lands where the scene is;
a missing recording is a clear error; and it serves as a zenoh depth-camera node."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest
import zenoh

from scoopcell.devices.errors import DeviceNotConnectedError
from scoopcell.devices.interfaces import CameraIntrinsics, DepthCamera
from scoopcell.devices.realsense_camera import RealSenseConfig, RealSenseDepthCamera
from scoopcell.devices.zenoh_client import DepthCameraClient
from scoopcell.devices.zenoh_config import loopback_settings, make_zenoh_config
from scoopcell.devices.zenoh_node import DeviceNode
from scoopcell.planners.specs import Pose
from scoopcell.vision.point_cloud import depth_to_points
from tests.peers.realsense_recording import write_recording

DEPTH = CameraIntrinsics(320, 240, 250.0, 250.0, 160.0, 120.0)
COLOR = CameraIntrinsics(320, 240, 300.0, 300.0, 165.0, 118.0)  # another lens, 15 mm to the side
BASELINE_M = (0.015, 0.0, 0.0)


@pytest.fixture(scope="module")
def recording(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A table 1.0 m away with a 0.2 m-tall box on it (depth pixels 140–180 × 100–140)."""
    depth = np.full((DEPTH.height_px, DEPTH.width_px), 1000, np.uint16)  # mm
    depth[100:140, 140:180] = 800
    color = np.zeros((COLOR.height_px, COLOR.width_px, 3), np.uint8)
    color[..., 1] = 200
    return write_recording(tmp_path_factory.mktemp("rs") / "box.db3", depth, color, DEPTH, COLOR, BASELINE_M)


def _camera(path: Path) -> RealSenseDepthCamera:
    # Looking straight down from 1 m above the table's origin (camera z = world −z).
    looking_down = Pose(xyz_m=(0.0, 0.0, 1.0), rpy_rad=(np.pi, 0.0, 0.0))
    return RealSenseDepthCamera(RealSenseConfig(playback_file=path, T_world_camera=looking_down))


def test_depth_is_aligned_to_colour_in_metres(recording: Path) -> None:
    with _camera(recording) as cam:
        assert isinstance(cam, DepthCamera)
        assert cam.depth_scale_m == pytest.approx(0.001)
        intr = cam.intrinsics()
        assert (intr.fx_px, intr.cx_px, intr.cy_px) == (300.0, 165.0, 118.0)  # the colour camera's
        f = cam.read_rgbd()
        assert f.depth_m.dtype == np.float32 and f.depth_m.shape == (240, 320)
        assert f.image_bgr.shape == (240, 320, 3) and int(f.image_bgr[0, 0, 1]) == 200
        box = np.argwhere(np.isclose(f.depth_m, 0.8, atol=1e-3))
        # The box's centre, seen from the colour camera: u = fx·(x + b)/z + cx, v = fy·y/z + cy.
        x = (159.5 - 160.0) / 250.0 * 0.8
        y = (119.5 - 120.0) / 250.0 * 0.8
        u, v = 300.0 * (x + 0.015) / 0.8 + 165.0, 300.0 * y / 0.8 + 118.0
        assert box[:, 1].mean() == pytest.approx(u, abs=1.0)
        assert box[:, 0].mean() == pytest.approx(v, abs=1.0)
        assert len(box) == pytest.approx(40 * 40 * (300 / 250) ** 2, rel=0.1)  # magnified by fx ratio
        # Back-projected with the frame's own intrinsics and pose: the box top is 0.2 m up.
        pts = depth_to_points(f.depth_m, f.intrinsics.matrix(), f.T_world_camera)
        assert np.percentile(pts[:, 2], 99) == pytest.approx(0.2, abs=0.005)
        assert np.median(pts[:, 2]) == pytest.approx(0.0, abs=0.005)
        assert f.seq == 1 and cam.read_rgbd().seq == 2
        assert cam.health() is None


def test_a_missing_recording_is_refused_by_name(tmp_path: Path) -> None:
    with pytest.raises(DeviceNotConnectedError, match="no RealSense recording"):
        _camera(tmp_path / "nothing.db3").connect()


def test_it_serves_as_a_zenoh_depth_camera_node(recording: Path) -> None:
    with (
        _camera(recording) as cam,
        zenoh.open(make_zenoh_config(loopback_settings())) as session,
    ):
        node = DeviceNode(session, "rs1", "camera", "depth_camera", cam, None)
        client = DepthCameraClient(session, "rs1", "camera", call_timeout_s=5.0)
        try:
            assert client.wait_alive(10.0)
            f = client.read_rgbd()
            assert f.intrinsics.fx_px == 300.0
            assert np.isclose(f.depth_m, 0.8, atol=1e-3).sum() > 1500
        finally:
            client.disconnect()
            node.close()
