"""The simulated cell on zenoh: its four devices served as nodes, and clients to reach them.

``scoopcell sim`` runs ``serve_sim_cell`` in its own process; ``scoopcell run`` hosts the same
nodes in-process but still talks to them only through the zenoh clients.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import zenoh

from devices.zenoh_client import ArmClient, CameraClient, ForceTorqueClient, GripperClient
from devices.zenoh_node import DeviceNode
from sim_cell.cell import SimCell

DEVICE_NAMES = ("arm", "gripper", "camera", "ft")


@dataclass
class ServedSimCell:
    """A sim cell whose devices are zenoh nodes."""

    sim: SimCell
    nodes: list[DeviceNode] = field(default_factory=list)

    def close(self) -> None:
        """Withdraw every node (their presence tokens first)."""
        for n in self.nodes:
            n.close()


def serve_sim_cell(
    session: zenoh.Session,
    cell_id: str,
    sim: SimCell,
    state_period_s: float | None = 0.05,
    frame_period_s: float | None = None,
) -> ServedSimCell:
    """Declare the arm, gripper, camera and F/T nodes of ``sim`` on ``session``."""
    served = ServedSimCell(sim)
    served.nodes = [
        DeviceNode(session, cell_id, "arm", "arm", sim.arm, state_period_s),
        DeviceNode(session, cell_id, "gripper", "gripper", sim.gripper, state_period_s),
        DeviceNode(session, cell_id, "camera", "camera", sim.camera, None, frame_period_s),
        DeviceNode(session, cell_id, "ft", "ft", sim.ft, state_period_s),
    ]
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


class DevicesNotFound(RuntimeError):
    """Some device never showed its presence token."""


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
    missing = [
        c.name
        for c in (clients.arm, clients.gripper, clients.camera, clients.ft)
        if not c.wait_alive(timeout_s)
    ]
    if missing:
        clients.disconnect()
        raise DevicesNotFound(
            f"no presence token from {', '.join(missing)} on cell {cell_id!r} within {timeout_s:.0f} s"
        )
    return clients
