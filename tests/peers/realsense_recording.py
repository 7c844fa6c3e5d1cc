"""A RealSense peer that runs here: librealsense's own software device, with a depth and a
colour sensor of given intrinsics and depth-to-colour extrinsics, fed synthetic frames and
written by librealsense's recorder to a ``.db3`` recording — which the driver then plays
back through the same pipeline, alignment and depth scale as a live camera."""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np
import pyrealsense2 as rs

from scoopcell.devices.interfaces import CameraIntrinsics


def _rs_intrinsics(cam: CameraIntrinsics) -> rs.intrinsics:
    i = rs.intrinsics()
    i.width, i.height = cam.width_px, cam.height_px
    i.fx, i.fy, i.ppx, i.ppy = cam.fx_px, cam.fy_px, cam.cx_px, cam.cy_px
    i.model = rs.distortion.brown_conrady
    i.coeffs = list(cam.distortion)
    return i


def _stream(kind: rs.stream, uid: int, cam: CameraIntrinsics, fmt: rs.format, bpp: int) -> rs.video_stream:
    s = rs.video_stream()
    s.type, s.index, s.uid = kind, 0, uid
    s.width, s.height, s.fps, s.bpp, s.fmt = cam.width_px, cam.height_px, 30, bpp, fmt
    s.intrinsics = _rs_intrinsics(cam)
    return s


def write_recording(
    path: Path,
    depth_units: np.ndarray,
    color_bgr: np.ndarray,
    depth_cam: CameraIntrinsics,
    color_cam: CameraIntrinsics,
    depth_to_color_m: tuple[float, float, float],
    depth_unit_m: float = 0.001,
    frames: int = 5,
) -> Path:
    """Record ``frames`` copies of one depth image (uint16 in ``depth_unit_m``) and one colour
    image, the colour camera offset by ``depth_to_color_m`` (in the depth camera's axes)."""
    dev = rs.software_device()
    depth_s, color_s = dev.add_sensor("Depth"), dev.add_sensor("Color")
    d_prof = depth_s.add_video_stream(_stream(rs.stream.depth, 0, depth_cam, rs.format.z16, 2))
    c_prof = color_s.add_video_stream(_stream(rs.stream.color, 1, color_cam, rs.format.bgr8, 3))
    depth_s.add_read_only_option(rs.option.depth_units, depth_unit_m)
    ext = rs.extrinsics()
    ext.rotation = [1.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, 1.0]
    ext.translation = list(depth_to_color_m)
    d_prof.register_extrinsics_to(c_prof, ext)
    dev.create_matcher(rs.matchers.default)
    recorder = rs.recorder(str(path), dev)
    queue = rs.frame_queue(16)
    depth_s.open(d_prof)
    color_s.open(c_prof)
    depth_s.start(queue)
    color_s.start(queue)
    depth = np.ascontiguousarray(depth_units, dtype=np.uint16)
    color = np.ascontiguousarray(color_bgr, dtype=np.uint8)
    for k in range(frames):
        for sensor, prof, pixels, bpp in ((depth_s, d_prof, depth, 2), (color_s, c_prof, color, 3)):
            f = rs.software_video_frame()
            f.pixels, f.bpp, f.stride = pixels, bpp, pixels.shape[1] * bpp
            f.timestamp, f.frame_number = k * 33.3, k
            f.domain = rs.timestamp_domain.hardware_clock
            f.profile = prof.as_video_stream_profile()
            if bpp == 2:
                f.depth_units = depth_unit_m
            sensor.on_video_frame(f)
        time.sleep(0.03)
    for sensor in (depth_s, color_s):
        sensor.stop()
        sensor.close()
    del recorder  # the recorder writes the file out when released
    return path
