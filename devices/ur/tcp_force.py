"""The UR controller's own TCP force/torque as a ForceTorqueSensor backend (ur-rtde)."""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np

from scoopcell.devices.errors import DeviceNotConnectedError
from scoopcell.devices.interfaces import Wrench
from scoopcell.devices.ur.rtde_arm import _default_receive, pose_matrix


class URTcpForce:
    """Wrench at the TCP in the TCP frame, from RTDE's actual TCP force (base frame), tared by ``zero``."""

    def __init__(self, host: str, receive_factory: Callable[[str], Any] = _default_receive) -> None:
        self.host, self._factory = host, receive_factory
        self.receive: Any = None
        self._bias = np.zeros(6)

    def connect(self) -> None:
        self.receive = self._factory(self.host)

    def disconnect(self) -> None:
        if self.receive is not None:
            self.receive.disconnect()
            self.receive = None

    def _raw(self) -> np.ndarray:
        if self.receive is None:
            raise DeviceNotConnectedError(f"UR at {self.host}: RTDE receive is not connected")
        f = np.asarray(self.receive.getActualTCPForce(), float)
        R = pose_matrix(list(self.receive.getActualTCPPose()))[:3, :3]
        return np.concatenate([R.T @ f[:3], R.T @ f[3:]])

    def zero(self) -> None:
        self._bias = self._raw()

    def wrench(self) -> Wrench:
        w = self._raw() - self._bias
        return Wrench(w[:3], w[3:], time.monotonic())
