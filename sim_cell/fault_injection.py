"""Faults an engineer injects into the simulated devices, to see what a controller does when
hardware misbehaves: a camera whose stream stops delivering fresh frames, a gripper motor
that reports a hardware error. (A device that vanishes altogether is its node withdrawn from
zenoh: ``app.tray.sim_service.ServedSimCell.withdraw``.)

``Faultable`` wraps a sim backend and stands in for it behind the same interface: while a
fault is set, its ``health()`` names the fault, and the calls the fault breaks raise
``DeviceError`` — as the real drivers do (a stale ESP32 frame, a Dynamixel alert).
"""

from __future__ import annotations

import threading
from typing import Any, Literal

from scoopcell.devices.errors import DeviceError

FaultKind = Literal["stale_frames", "motor_error"]

# What each fault breaks; reading state and stop keep working (a stop must always get through).
BROKEN_BY: dict[str, frozenset[str]] = {
    "stale_frames": frozenset({"read"}),
    "motor_error": frozenset({"open", "close"}),
}
FAULT_TEXT: dict[str, str] = {
    "stale_frames": "no fresh frame from the camera for over 1 s (stream stalled)",
    "motor_error": "motor 1 reports hardware error overload",
}


class Faultable:
    """A sim backend that can be made faulty (thread-safe); otherwise it is the backend."""

    def __init__(self, backend: Any) -> None:
        self._backend = backend
        self._lock = threading.Lock()
        self._fault: str | None = None

    @property
    def fault(self) -> str | None:
        """The injected fault, None when the device is well."""
        return self._fault

    def inject(self, fault: FaultKind) -> None:
        """Make the device faulty until ``clear``."""
        if fault not in BROKEN_BY:
            raise ValueError(f"unknown fault {fault!r} (known: {sorted(BROKEN_BY)})")
        with self._lock:
            self._fault = fault

    def clear(self) -> None:
        """The device is well again."""
        with self._lock:
            self._fault = None

    def health(self) -> str | None:
        """None when well; else the fault, in the words the real driver would use."""
        f = self._fault
        return None if f is None else FAULT_TEXT[f]

    def __getattr__(self, name: str) -> Any:
        attr = getattr(self._backend, name)
        if not callable(attr):
            return attr

        def call(*args: Any, **kwargs: Any) -> Any:
            f = self._fault
            if f is not None and name in BROKEN_BY[f]:
                raise DeviceError(FAULT_TEXT[f])
            return attr(*args, **kwargs)

        return call
