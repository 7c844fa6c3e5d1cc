"""The simulated tray cell on zenoh: its four devices served as nodes, and clients to reach them."""

from __future__ import annotations

import json
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import zenoh

from scoopcell.app.services.presence import require_present
from scoopcell.devices.limited_arm import LimitedArm
from scoopcell.devices.limited_gripper import LimitedGripper
from scoopcell.devices.zenoh_client import ArmClient, CameraClient, ForceTorqueClient, GripperClient
from scoopcell.devices.zenoh_node import DeviceNode
from scoopcell.sim_cell.fault_injection import BROKEN_BY, Faultable
from scoopcell.sim_cell.tray.cell import SimCell

DEVICE_NAMES = ("arm", "gripper", "camera", "ft")


SIM_FAULTS = ("vanish", "clear", *BROKEN_BY)


@dataclass
class ServedSimCell:
    """A sim cell whose devices are zenoh nodes, each backend behind a ``Faultable``."""

    sim: SimCell
    session: zenoh.Session
    cell_id: str
    state_period_s: float | None
    frame_period_s: float | None
    backends: dict[str, Faultable] = field(default_factory=dict)
    nodes: dict[str, DeviceNode] = field(default_factory=dict)
    _lock: threading.Lock = field(default_factory=threading.Lock)
    _control: list[Any] = field(default_factory=list)

    def _declare(self, name: str) -> DeviceNode:
        periods = (None, self.frame_period_s) if name == "camera" else (self.state_period_s, None)
        return DeviceNode(self.session, self.cell_id, name, name, self.backends[name], *periods)  # type: ignore[arg-type]

    def withdraw(self, name: str) -> None:
        """Take the device off zenoh as if its process died (presence token gone, no replies).
        The arm stops first, as a real arm does when its driver stops streaming."""
        with self._lock:
            node = self.nodes.pop(name, None)
            if node is None:
                return
            if name == "arm":
                self.sim.arm.stop()
            node.close()  # no new motion gets in; one that slipped in meanwhile is stopped too
            if name == "arm":
                # Until no motion call is planning or streaming (one whose request was already
                # in the node's hands when it closed starts after the first stop), and at
                # least a moment for such a request to reach the arm.
                t0 = time.monotonic()
                while time.monotonic() < t0 + 5.0 and (self.sim.arm.busy or time.monotonic() < t0 + 0.2):
                    self.sim.arm.stop()
                    time.sleep(0.002)

    def restore(self, name: str) -> None:
        """Bring a withdrawn device back and clear any fault it had."""
        with self._lock:
            self.backends[name].clear()
            if name not in self.nodes:
                self.nodes[name] = self._declare(name)

    def apply_fault(self, device: str, fault: str) -> None:
        """One ``sim/fault`` command (see the module doc); ValueError when it makes no sense."""
        if device not in self.backends:
            raise ValueError(f"unknown device {device!r} (known: {', '.join(DEVICE_NAMES)})")
        if fault == "vanish":
            self.withdraw(device)
        elif fault == "clear":
            self.restore(device)
        elif fault in BROKEN_BY:
            if (fault == "stale_frames") != (device == "camera") or (fault == "motor_error") != (
                device == "gripper"
            ):
                raise ValueError(f"fault {fault!r} does not apply to the {device}")
            self.backends[device].inject(fault)  # type: ignore[arg-type]
        else:
            raise ValueError(f"unknown fault {fault!r} (known: {', '.join(SIM_FAULTS)})")

    def serve_control(
        self,
        items_report: Callable[[], dict[str, Any]] | None = None,
        restock: Callable[[dict[str, Any]], dict[str, Any]] | None = None,
    ) -> None:
        """Declare ``sim/fault`` (and ``sim/items`` when ``items_report`` is given,
        ``sim/restock`` when ``restock`` is: it takes the request's JSON body, returns the
        reply's fields or raises ValueError)."""
        prefix = f"scoopcell/{self.cell_id}/sim"
        self._control.append(self.session.declare_queryable(f"{prefix}/fault", self._on_fault))
        if restock is not None:
            self._control.append(
                self.session.declare_queryable(f"{prefix}/restock", lambda q: self._on_restock(q, restock))
            )
        if items_report is not None:

            def on_items(query: zenoh.Query) -> None:
                try:
                    with self.sim.world.lock:
                        body = {"ok": True, "error": None, **items_report()}
                    query.reply(query.key_expr, json.dumps(body).encode())
                finally:
                    query.drop()

            self._control.append(self.session.declare_queryable(f"{prefix}/items", on_items))

    def _on_fault(self, query: zenoh.Query) -> None:
        try:
            raw = query.payload.to_bytes() if query.payload is not None else b""
            body = json.loads(raw or b"{}")
            if not isinstance(body, dict):
                raise ValueError('expected {"device": ..., "fault": ...}')
            device, fault = str(body.get("device", "")), str(body.get("fault", ""))
            errors: list[str] = []

            def run() -> None:
                try:
                    self.apply_fault(device, fault)
                except ValueError as e:
                    errors.append(str(e))

            done = threading.Thread(target=run)
            done.start()
            done.join(10.0)
            reply = {"ok": not errors, "error": errors[0] if errors else None}
        except (ValueError, UnicodeDecodeError) as e:
            reply = {"ok": False, "error": f"bad sim/fault request: {e}"}
        _reply_json(query, reply)

    def _on_restock(self, query: zenoh.Query, restock: Callable[[dict[str, Any]], dict[str, Any]]) -> None:
        try:
            raw = query.payload.to_bytes() if query.payload is not None else b""
            body = json.loads(raw or b"{}")
            if not isinstance(body, dict):
                raise ValueError('expected {"sources": {container: {item, count}}, "seed": N}')
            if self.sim.arm.moving:
                raise ValueError("the arm is moving: restock between orders")
            reply = {"ok": True, "error": None, **restock(body)}
        except (ValueError, UnicodeDecodeError) as e:
            reply = {"ok": False, "error": f"bad sim/restock request: {e}"}
        _reply_json(query, reply)

    def close(self) -> None:
        """Withdraw every node (their presence tokens first) and the control keys."""
        for q in self._control:
            q.undeclare()
        with self._lock:
            for n in self.nodes.values():
                n.close()
            self.nodes.clear()


def _reply_json(query: zenoh.Query, reply: dict[str, Any]) -> None:
    """Answer ``query`` with ``reply`` as JSON, and end it."""
    try:
        query.reply(query.key_expr, json.dumps(reply).encode())
    finally:
        query.drop()


def serve_sim_cell(
    session: zenoh.Session,
    cell_id: str,
    sim: SimCell,
    state_period_s: float | None = 0.05,
    frame_period_s: float | None = None,
) -> ServedSimCell:
    """Declare the arm, gripper, camera and F/T nodes of ``sim`` on ``session``."""
    served = ServedSimCell(sim, session, cell_id, state_period_s, frame_period_s)
    for name in DEVICE_NAMES:
        backend = getattr(sim, name)
        if name == "arm":  # limits at the device: whoever calls the node, not only our planner
            backend = LimitedArm(sim.arm, sim.arm.safety, sim.arm.kin.fk)
        elif name == "gripper":
            backend = LimitedGripper(sim.gripper, sim.gripper.spec.max_close_effort)
        served.backends[name] = Faultable(backend)
        served.nodes[name] = served._declare(name)
    return served


@dataclass
class CellClients:
    """Zenoh clients of a cell's four devices."""

    arm: ArmClient
    gripper: GripperClient
    camera: CameraClient
    ft: ForceTorqueClient

    def disconnect(self) -> None:
        """Stop watching the devices."""
        for c in (self.arm, self.gripper, self.camera, self.ft):
            c.disconnect()


def connect_cell(
    session: zenoh.Session, cell_id: str, timeout_s: float = 10.0, call_timeout_s: float = 5.0
) -> CellClients:
    """Clients of the cell's devices, once each one is present (DevicesNotFound otherwise)."""
    clients = CellClients(
        arm=ArmClient(session, cell_id, "arm", call_timeout_s),
        gripper=GripperClient(session, cell_id, "gripper", call_timeout_s),
        camera=CameraClient(session, cell_id, "camera", call_timeout_s),
        ft=ForceTorqueClient(session, cell_id, "ft", call_timeout_s),
    )
    require_present([clients.arm, clients.gripper, clients.camera, clients.ft], cell_id, timeout_s)
    return clients
