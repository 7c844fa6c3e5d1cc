"""Typed errors a device call can raise; each names what went wrong in its message."""

from __future__ import annotations


class DeviceError(RuntimeError):
    """A device refused or failed a command."""


class DeviceNotConnectedError(DeviceError, ConnectionError):
    """The device is not connected (never was, or was disconnected)."""


class DeviceLost(DeviceError, ConnectionError):
    """The device vanished during or before a call (its presence token went away)."""


class MotionRejected(DeviceError, ValueError):
    """A motion command was refused before anything moved: unreachable, colliding or beyond a limit."""
