"""The simulated SSG bench on zenoh: its four devices (``arm``, ``hand``, ``camera``, ``ft``)
served as nodes, and the clients a controller reaches them with. ``scoopcell sim`` with an
SSG bench file runs ``serve_ssg_bench`` in its own process; ``scoopcell grasp`` hosts the
same nodes in-process and still drives them only through the clients."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import zenoh

from scoopcell.app.services.presence import require_present
from scoopcell.devices.limited_arm import LimitedArm
from scoopcell.devices.limited_gripper import LimitedScoopHand
from scoopcell.devices.rpc_schema import DeviceKind
from scoopcell.devices.zenoh_client import ArmClient, DepthCameraClient, ForceTorqueClient, ScoopHandClient
from scoopcell.devices.zenoh_node import DeviceNode
from scoopcell.sim_cell.scoop_grasp.bench import SsgSimCell

SSG_DEVICES: dict[str, DeviceKind] = {
    "arm": "arm",
    "hand": "scoop_hand",
    "camera": "depth_camera",
    "ft": "ft",
}


@dataclass
class ServedSsgBench:
    """An SSG bench whose devices are zenoh nodes."""

    sim: SsgSimCell
    nodes: dict[str, DeviceNode] = field(default_factory=dict)

    def close(self) -> None:
        """Withdraw every node (presence tokens first)."""
        for n in self.nodes.values():
            n.close()
        self.nodes.clear()


def _limited(sim: SsgSimCell, name: str) -> Any:
    """The device ``name`` of the bench behind its own limits (arm: the cell's safety limits;
    hand: the hand's maximum effort), whoever calls its node."""
    if name == "arm":
        return LimitedArm(sim.arm, sim.arm.safety, sim.arm.kin.fk)
    if name == "hand":
        return LimitedScoopHand(sim.hand, sim.hand.spec.max_effort)
    return getattr(sim, name)


def serve_ssg_bench(
    session: zenoh.Session, cell_id: str, sim: SsgSimCell, state_period_s: float | None = 0.05
) -> ServedSsgBench:
    """Declare the bench's four device nodes on ``session``."""
    served = ServedSsgBench(sim)
    for name, kind in SSG_DEVICES.items():
        served.nodes[name] = DeviceNode(
            session,
            cell_id,
            name,
            kind,
            # limits at the device: whoever calls the arm's node, not only our planner
            _limited(sim, name),
            state_period_s if kind != "depth_camera" else None,
        )
    return served


@dataclass
class SsgBenchClients:
    """Zenoh clients of the bench's devices."""

    arm: ArmClient
    hand: ScoopHandClient
    camera: DepthCameraClient
    ft: ForceTorqueClient

    def disconnect(self) -> None:
        """Stop watching the devices."""
        for c in (self.arm, self.hand, self.camera, self.ft):
            c.disconnect()


def connect_ssg_bench(
    session: zenoh.Session, cell_id: str, timeout_s: float = 10.0, call_timeout_s: float = 5.0
) -> SsgBenchClients:
    """Clients of the bench's devices once each is present (``DevicesNotFound`` otherwise)."""
    c = SsgBenchClients(
        arm=ArmClient(session, cell_id, "arm", call_timeout_s),
        hand=ScoopHandClient(session, cell_id, "hand", call_timeout_s),
        camera=DepthCameraClient(session, cell_id, "camera", call_timeout_s),
        ft=ForceTorqueClient(session, cell_id, "ft", call_timeout_s),
    )
    require_present([c.arm, c.hand, c.camera, c.ft], cell_id, timeout_s)
    return c
