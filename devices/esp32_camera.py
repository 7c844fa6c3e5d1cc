"""The ESP32 camera stream as a Camera backend, read with OpenCV's VideoCapture.

RTSP (as in the thesis) and MJPEG over HTTP (what the usual ESP32-CAM firmware serves) both
go through VideoCapture's FFmpeg backend. A reader thread keeps only the newest frame — no
buffer grows — and reconnects with exponential backoff when the stream drops. ``read`` returns
the newest frame and refuses one older than ``stale_after_s``; ``frame_age_s`` tells the age.
"""

from __future__ import annotations

import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Annotated

import cv2
import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from scoopcell.devices.errors import DeviceError, DeviceNotConnectedError
from scoopcell.devices.interfaces import CameraIntrinsics, Frame
from scoopcell.vision.calibration import Calibration


class StaleFrame(DeviceError):
    """The stream delivered no fresh frame for longer than allowed."""


class Esp32CameraConfig(BaseModel):
    """Where the stream is and how patiently to read it."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    url: str
    calibration_file: Path | None = None
    hfov_rad: Annotated[float, Field(gt=0.1, lt=3.0)] = 1.15  # used when no calibration file exists
    open_timeout_s: Annotated[float, Field(gt=0.0, le=60.0)] = 3.0
    read_timeout_s: Annotated[float, Field(gt=0.0, le=60.0)] = 1.0
    reconnect_min_s: Annotated[float, Field(gt=0.0, le=10.0)] = 0.1
    reconnect_max_s: Annotated[float, Field(gt=0.0, le=60.0)] = 5.0
    stale_after_s: Annotated[float, Field(gt=0.0, le=60.0)] = 1.0


class Esp32Camera:
    """Camera backend for an ESP32 camera stream."""

    def __init__(self, config: Esp32CameraConfig, clock: Callable[[], float] = time.monotonic) -> None:
        self.config, self._clock = config, clock
        self._lock = threading.Lock()
        self._latest: tuple[np.ndarray, float, int] | None = None
        self._seq = 0
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None
        self.reconnects = 0
        self._calibration = Calibration.load(config.calibration_file) if config.calibration_file else None

    def connect(self) -> None:
        """Start the reader thread (it keeps reconnecting until ``disconnect``)."""
        if self._thread is None:
            self._stop.clear()
            self._thread = threading.Thread(target=self._reader, daemon=True, name="esp32-camera")
            self._thread.start()

    def disconnect(self) -> None:
        """Stop the reader."""
        self._stop.set()
        if self._thread is not None:
            self._thread.join(self.config.open_timeout_s + self.config.read_timeout_s + 1.0)
            self._thread = None

    def __enter__(self) -> Esp32Camera:
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.disconnect()

    def _open(self) -> cv2.VideoCapture:
        params = [
            cv2.CAP_PROP_OPEN_TIMEOUT_MSEC, int(self.config.open_timeout_s * 1000),
            cv2.CAP_PROP_READ_TIMEOUT_MSEC, int(self.config.read_timeout_s * 1000),
        ]  # fmt: skip
        return cv2.VideoCapture(self.config.url, cv2.CAP_FFMPEG, params)

    def _reader(self) -> None:
        backoff = self.config.reconnect_min_s
        while not self._stop.is_set():
            cap = self._open()
            if cap.isOpened():
                backoff = self.config.reconnect_min_s
                while not self._stop.is_set():
                    ok, img = cap.read()
                    if not ok or img is None:
                        break
                    with self._lock:
                        self._seq += 1
                        self._latest = (img, self._clock(), self._seq)
            cap.release()
            if self._stop.wait(backoff):
                return
            self.reconnects += 1
            backoff = min(backoff * 2.0, self.config.reconnect_max_s)

    def frame_age_s(self) -> float | None:
        """Seconds since the newest frame arrived (None before the first)."""
        with self._lock:
            return None if self._latest is None else self._clock() - self._latest[1]

    def health(self) -> str | None:
        """None while frames arrive fresh; otherwise why the stream is not usable."""
        age = self.frame_age_s()
        if age is None:
            return f"no frame yet from {self.config.url}"
        if age > self.config.stale_after_s:
            return f"no fresh frame from {self.config.url} for {age:.1f} s"
        return None

    def intrinsics(self) -> CameraIntrinsics:
        """From the calibration file, or a nominal pinhole from the newest frame's size."""
        c = self._calibration
        if c is not None:
            return CameraIntrinsics(c.width_px, c.height_px, c.fx_px, c.fy_px, c.cx_px, c.cy_px, c.distortion)
        with self._lock:
            if self._latest is None:
                raise DeviceNotConnectedError(f"no frame yet from {self.config.url}")
            h, w = self._latest[0].shape[:2]
        f = (w / 2.0) / np.tan(self.config.hfov_rad / 2.0)
        return CameraIntrinsics(w, h, float(f), float(f), w / 2.0, h / 2.0)

    def read(self) -> Frame:
        """The newest frame; StaleFrame if it is older than ``stale_after_s``."""
        with self._lock:
            latest = self._latest
        if latest is None:
            raise DeviceNotConnectedError(f"no frame yet from {self.config.url}")
        img, stamp, seq = latest
        age = self._clock() - stamp
        if age > self.config.stale_after_s:
            raise StaleFrame(f"newest frame from {self.config.url} is {age:.2f} s old")
        return Frame(image_bgr=img, stamp_s=stamp, seq=seq, intrinsics=self.intrinsics())
