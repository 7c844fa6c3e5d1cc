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


class BadRequest(DeviceError, ValueError):
    """A request was malformed (not JSON, unknown method, wrong or out-of-range arguments)."""


class DeviceBusy(DeviceError):
    """The device is executing a motion and refuses a second one."""


class MotionBlocked(DeviceError):
    """A motion ended far from its goal: something the plan did not know held the arm."""


class DeviceTimeout(DeviceError, TimeoutError):
    """A device call got no reply within its timeout."""


ERROR_KINDS: dict[str, type[DeviceError]] = {
    cls.__name__: cls
    for cls in (
        DeviceError,
        DeviceNotConnectedError,
        DeviceLost,
        MotionRejected,
        BadRequest,
        DeviceBusy,
        DeviceTimeout,
    )
}


def error_from_reply(kind: str, message: str) -> DeviceError:
    """The typed exception for an error reply's kind (DeviceError for kinds we do not know)."""
    cls = ERROR_KINDS.get(kind, DeviceError)
    return cls(message if cls is not DeviceError or kind == "DeviceError" else f"{kind}: {message}")
