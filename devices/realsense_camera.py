"""An Intel RealSense RGB-D camera (D400 series; the thesis's Kinect One is discontinued) as
a DepthCamera backend, through librealsense's ``pyrealsense2``.

The pipeline streams depth (z16) and colour (bgr8); each frameset is aligned to the colour
stream (``rs.align``: depth resampled into the colour camera's pixels with the device's
depth-to-colour extrinsics), the depth scaled to metres with the device's depth scale, and the
colour stream's intrinsics and distortion reported as the frame's. ``T_world_camera`` comes
from the bench file (an extrinsic calibration). ``playback_file`` plays a librealsense
recording (``.db3``/``.bag``) instead of a live device: the same code path, for replays and for
the tests (``tests/peers/realsense_recording.py`` writes one with librealsense's software
device). ``pyrealsense2`` needs ``libusb-1.0`` on the machine (``make test`` installs it).
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Annotated, Any

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from scoopcell.devices.errors import DeviceLost, DeviceNotConnectedError
from scoopcell.devices.interfaces import CameraIntrinsics, RgbdFrame
from scoopcell.planners.specs import Pose


class RealSenseConfig(BaseModel):
    """Which camera (``serial``; the first one found when None) or which recording, the stream
    size and rate, how long a frame may take, and the camera's pose in the world (OpenCV axes:
    z forward, x right, y down)."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    serial: str | None = None
    playback_file: Path | None = None
    width_px: Annotated[int, Field(ge=64, le=1920)] = 640
    height_px: Annotated[int, Field(ge=48, le=1080)] = 480
    fps: Annotated[int, Field(ge=1, le=90)] = 30
    frame_timeout_s: Annotated[float, Field(gt=0.0, le=30.0)] = 1.0
    T_world_camera: Pose = Pose()


def _import_rs() -> Any:
    try:
        import pyrealsense2 as rs
    except ImportError as e:  # libusb missing, or the wheel absent on this platform
        raise DeviceNotConnectedError(
            f"pyrealsense2 cannot be imported ({e}); install libusb-1.0 (apt-get install libusb-1.0-0)"
        ) from e
    return rs


class RealSenseDepthCamera:
    """DepthCamera backend for an Intel RealSense (or a recording of one)."""

    def __init__(self, config: RealSenseConfig, clock: Callable[[], float] = time.monotonic) -> None:
        self.config, self._clock = config, clock
        self._rs: Any = None
        self._pipeline: Any = None
        self._align: Any = None
        self._depth_scale_m = 0.0
        self._intrinsics: CameraIntrinsics | None = None
        self._seq = 0
        self._lock = threading.Lock()
        self._error: str | None = None

    # -- lifecycle ------------------------------------------------------------------------
    def connect(self) -> None:
        """Start the pipeline on the camera (or the recording) and read its depth scale and
        colour intrinsics."""
        rs = self._rs = _import_rs()
        c = self.config
        cfg = rs.config()
        if c.playback_file is not None:
            if not c.playback_file.is_file():
                raise DeviceNotConnectedError(f"no RealSense recording at {c.playback_file}")
            cfg.enable_device_from_file(str(c.playback_file), repeat_playback=True)
        else:
            if c.serial:
                cfg.enable_device(c.serial)
            cfg.enable_stream(rs.stream.depth, c.width_px, c.height_px, rs.format.z16, c.fps)
            cfg.enable_stream(rs.stream.color, c.width_px, c.height_px, rs.format.bgr8, c.fps)
        pipeline = rs.pipeline()
        try:
            profile = pipeline.start(cfg)
        except RuntimeError as e:
            which = c.playback_file or (c.serial or "any RealSense")
            raise DeviceNotConnectedError(f"cannot start the RealSense pipeline on {which}: {e}") from e
        device = profile.get_device()
        if c.playback_file is not None:
            device.as_playback().set_real_time(False)  # every recorded frame, in order
        self._depth_scale_m = float(device.first_depth_sensor().get_depth_scale())
        color = profile.get_stream(rs.stream.color).as_video_stream_profile().get_intrinsics()
        self._intrinsics = CameraIntrinsics(
            width_px=int(color.width),
            height_px=int(color.height),
            fx_px=float(color.fx),
            fy_px=float(color.fy),
            cx_px=float(color.ppx),
            cy_px=float(color.ppy),
            distortion=tuple(float(k) for k in color.coeffs),
        )
        self._align = rs.align(rs.stream.color)
        self._pipeline = pipeline
        self._error = None

    def disconnect(self) -> None:
        """Stop the pipeline."""
        with self._lock:
            if self._pipeline is not None:
                self._pipeline.stop()
                self._pipeline = None

    def __enter__(self) -> RealSenseDepthCamera:
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.disconnect()

    # -- the DepthCamera interface --------------------------------------------------------
    @property
    def depth_scale_m(self) -> float:
        """Metres per depth unit (the device's; 0.001 on a D435)."""
        return self._depth_scale_m

    def intrinsics(self) -> CameraIntrinsics:
        """The colour camera's intrinsics: the frames' depth is aligned to its pixels."""
        if self._intrinsics is None:
            raise DeviceNotConnectedError("the RealSense is not connected")
        return self._intrinsics

    def read_rgbd(self) -> RgbdFrame:
        """The next frameset, depth aligned to colour (m along the optical axis, 0 where the
        camera measured nothing); DeviceLost when no frame comes within the timeout."""
        with self._lock:
            if self._pipeline is None:
                raise DeviceNotConnectedError("the RealSense is not connected")
            try:
                frames = self._pipeline.wait_for_frames(int(self.config.frame_timeout_s * 1000))
            except RuntimeError as e:
                self._error = f"no frame within {self.config.frame_timeout_s} s: {e}"
                raise DeviceLost(f"RealSense: {self._error}") from e
            aligned = self._align.process(frames)
            depth, color = aligned.get_depth_frame(), aligned.get_color_frame()
            if not depth or not color:
                raise DeviceLost("RealSense: a frameset without depth or colour")
            self._seq += 1
            self._error = None
            return RgbdFrame(
                image_bgr=np.asanyarray(color.get_data()).copy(),
                depth_m=(np.asanyarray(depth.get_data()).astype(np.float32) * self._depth_scale_m),
                T_world_camera=self.config.T_world_camera.matrix(),
                intrinsics=self.intrinsics(),
                stamp_s=self._clock(),
                seq=self._seq,
            )

    def health(self) -> str | None:
        """None while frames come; otherwise what went wrong last."""
        if self._pipeline is None:
            return "not connected"
        return self._error
