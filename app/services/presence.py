"""Waiting for a cell's device nodes to be present on zenoh before a controller starts."""

from __future__ import annotations

from scoopcell.devices.zenoh_client import DeviceClient


class DevicesNotFound(RuntimeError):
    """Some device never showed its presence token."""


def require_present(clients: list[DeviceClient], cell_id: str, timeout_s: float) -> None:
    """Wait for every client's device; disconnect them all and raise ``DevicesNotFound``
    naming the missing ones if any stays away for ``timeout_s``."""
    missing = [c.name for c in clients if not c.wait_alive(timeout_s)]
    if missing:
        for c in clients:
            c.disconnect()
        raise DevicesNotFound(
            f"no presence token from {', '.join(missing)} on cell {cell_id!r} within {timeout_s:.0f} s"
        )
