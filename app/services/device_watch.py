"""Presence and health of a cell's devices, watched over zenoh.

A device is well when its node's liveliness token is seen (``dev/<name>/alive``) and its last
``dev/<name>/health`` message said ok. The watch calls back on every change, so a controller
can put the cell in fault the moment an arm, gripper, camera or F/T sensor vanishes, a camera
stops delivering fresh frames or a motor reports an error.
"""

from __future__ import annotations

import json
import threading
from collections.abc import Callable
from dataclasses import dataclass

import zenoh


@dataclass(frozen=True)
class DeviceStatus:
    """What the watch knows of one device."""

    present: bool
    error: str | None = None

    @property
    def well(self) -> bool:
        """Present and reporting no fault."""
        return self.present and self.error is None

    def as_dict(self) -> dict[str, object]:
        """As published in the cell's state."""
        return {"present": self.present, "error": self.error}


class DeviceWatch:
    """Watches ``names`` of cell ``cell_id``; ``on_change(name, status)`` on every change (on a
    zenoh thread: be quick)."""

    def __init__(
        self,
        session: zenoh.Session,
        cell_id: str,
        names: tuple[str, ...],
        on_change: Callable[[str, DeviceStatus], None],
    ) -> None:
        self._prefix = f"scoopcell/{cell_id}/dev"
        self._lock = threading.Lock()
        self._status = {n: DeviceStatus(False) for n in names}
        self._on_change = on_change
        self._presence = session.liveliness().declare_subscriber(
            f"{self._prefix}/*/alive", self._on_presence, history=True
        )
        self._health = session.declare_subscriber(f"{self._prefix}/*/health", self._on_health)

    def _name(self, key: zenoh.KeyExpr) -> str | None:
        parts = str(key).split("/")
        name = parts[3] if len(parts) > 4 else None
        return name if name in self._status else None

    def _set(self, name: str, status: DeviceStatus) -> None:
        with self._lock:
            if self._status[name] == status:
                return
            self._status[name] = status
        self._on_change(name, status)

    def _on_presence(self, sample: zenoh.Sample) -> None:
        name = self._name(sample.key_expr)
        if name is None:
            return
        if sample.kind == zenoh.SampleKind.PUT:
            self._set(name, DeviceStatus(True, self._status[name].error))
        else:
            self._set(name, DeviceStatus(False, None))

    def _on_health(self, sample: zenoh.Sample) -> None:
        name = self._name(sample.key_expr)
        if name is None:
            return
        try:
            msg = json.loads(sample.payload.to_bytes())
            error = None if msg.get("ok") else str(msg.get("error") or "unwell")
        except (ValueError, AttributeError):
            error = "sent an unreadable health message"
        with self._lock:
            present = self._status[name].present
        if present:
            self._set(name, DeviceStatus(True, error))

    def status(self) -> dict[str, DeviceStatus]:
        """Every device's status now."""
        with self._lock:
            return dict(self._status)

    def problems(self) -> list[str]:
        """Why the devices are not all well (empty when they are)."""
        out = []
        for name, st in self.status().items():
            if not st.present:
                out.append(f"the {name} is not present")
            elif st.error:
                out.append(f"the {name}: {st.error}")
        return out

    def close(self) -> None:
        """Stop watching."""
        self._presence.undeclare()
        self._health.undeclare()
