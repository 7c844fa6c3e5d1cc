"""An ATI Net F/T (or compatible) wrist force/torque sensor over UDP RDT, as a
ForceTorqueSensor backend.

RDT: the client sends an 8-byte request (header 0x1234, command, sample count; big-endian) to
UDP port 49152; the sensor streams 36-byte records (RDT sequence, F/T sequence, status, then
Fx Fy Fz Tx Ty Tz as int32 counts). A reader thread keeps the newest record; ``zero`` takes it
as the bias; a reading older than ``stale_after_s`` or with a status error is refused.
"""

from __future__ import annotations

import contextlib
import socket
import struct
import threading
import time
from collections.abc import Callable
from typing import Annotated

import numpy as np
from pydantic import BaseModel, ConfigDict, Field

from scoopcell.devices.errors import DeviceError, DeviceNotConnectedError
from scoopcell.devices.interfaces import Wrench

RDT_HEADER = 0x1234
CMD_STOP, CMD_START_STREAMING = 0x0000, 0x0002
REQUEST = struct.Struct(">HHI")
RECORD = struct.Struct(">III6i")


class StaleReading(DeviceError):
    """The sensor sent nothing for longer than allowed."""


class NetFtConfig(BaseModel):
    """Where the sensor is and how to scale its counts."""

    model_config = ConfigDict(extra="forbid", frozen=True)

    host: str
    port: Annotated[int, Field(ge=1, le=65535)] = 49152
    counts_per_force: Annotated[float, Field(gt=0)] = 1_000_000.0
    counts_per_torque: Annotated[float, Field(gt=0)] = 1_000_000.0
    stale_after_s: Annotated[float, Field(gt=0.0, le=10.0)] = 0.1


class AtiNetFt:
    """ForceTorqueSensor backend streaming RDT records."""

    def __init__(self, config: NetFtConfig, clock: Callable[[], float] = time.monotonic) -> None:
        self.config, self._clock = config, clock
        self._sock: socket.socket | None = None
        self._latest: tuple[np.ndarray, float, int] | None = None
        self._bias = np.zeros(6)
        self._lock = threading.Lock()
        self._stop = threading.Event()
        self._thread: threading.Thread | None = None

    def connect(self) -> None:
        """Open the socket and ask the sensor to stream."""
        self._sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        self._sock.settimeout(0.05)
        self._send(CMD_START_STREAMING)
        self._stop.clear()
        self._thread = threading.Thread(target=self._reader, daemon=True, name="netft")
        self._thread.start()

    def _send(self, command: int) -> None:
        if self._sock is None:
            raise DeviceNotConnectedError("the F/T sensor is not connected")
        self._sock.sendto(REQUEST.pack(RDT_HEADER, command, 0), (self.config.host, self.config.port))

    def disconnect(self) -> None:
        """Ask the sensor to stop streaming and close the socket."""
        if self._sock is None:
            return
        with contextlib.suppress(OSError):
            self._send(CMD_STOP)
        self._stop.set()
        if self._thread is not None:
            self._thread.join(1.0)
        self._sock.close()
        self._sock = None

    def __enter__(self) -> AtiNetFt:
        self.connect()
        return self

    def __exit__(self, *exc: object) -> None:
        self.disconnect()

    def _reader(self) -> None:
        assert self._sock is not None
        scale = np.array([self.config.counts_per_force] * 3 + [self.config.counts_per_torque] * 3)
        while not self._stop.is_set():
            try:
                data, _ = self._sock.recvfrom(1024)
            except (TimeoutError, OSError):
                continue
            if len(data) != RECORD.size:
                continue  # not an RDT record: ignore rather than trust it
            _, _, status, *counts = RECORD.unpack(data)
            with self._lock:
                self._latest = (np.asarray(counts, float) / scale, self._clock(), status)

    def _reading(self) -> np.ndarray:
        with self._lock:
            latest = self._latest
        if latest is None:
            raise DeviceNotConnectedError(f"no reading yet from the F/T sensor at {self.config.host}")
        values, stamp, status = latest
        age = self._clock() - stamp
        if age > self.config.stale_after_s:
            raise StaleReading(f"F/T sensor at {self.config.host}: newest reading is {age:.2f} s old")
        if status & 0x80000000:
            raise DeviceError(f"F/T sensor at {self.config.host} reports status 0x{status:08x}")
        return values

    def zero(self) -> None:
        """Take the current reading as the bias."""
        self._bias = self._reading().copy()

    def wrench(self) -> Wrench:
        """The biased wrench in the sensor frame (N, N·m)."""
        w = self._reading() - self._bias
        return Wrench(w[:3].copy(), w[3:].copy(), self._clock())
