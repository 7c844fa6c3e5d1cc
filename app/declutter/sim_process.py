"""``scoopcell sim`` of a declutter cell with the Soft ScoopGripper: its four devices (``arm``,
``hand``, ``camera``, ``ft``) as zenoh nodes in one process and one world, a test case's
objects on the table."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path

import zenoh

from scoopcell.app.config.loading import ConfigError
from scoopcell.app.declutter.config import load_cell_file
from scoopcell.app.declutter.scenes import PlacedEntry
from scoopcell.app.declutter.session import DeclutterSession
from scoopcell.app.services.sim_process import _pace, _serve_until_signalled
from scoopcell.devices.interfaces import ScoopHand
from scoopcell.devices.limited_arm import LimitedArm
from scoopcell.devices.limited_gripper import LimitedScoopHand
from scoopcell.devices.rpc_schema import DeviceKind
from scoopcell.devices.zenoh_config import make_zenoh_config
from scoopcell.devices.zenoh_node import DeviceNode
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
from scoopcell.planners.objects import GraspObject

DECLUTTER_DEVICES: dict[str, DeviceKind] = {
    "arm": "arm",
    "hand": "scoop_hand",
    "camera": "depth_camera",
    "ft": "ft",
}


@dataclass
class ServedDeclutterCell:
    """A declutter cell whose devices are zenoh nodes."""

    session: DeclutterSession
    nodes: dict[str, DeviceNode] = field(default_factory=dict)

    def close(self) -> None:
        """Withdraw every node."""
        for n in self.nodes.values():
            n.close()
        self.nodes.clear()


def serve_declutter_cell(
    zs: zenoh.Session, cell_id: str, session: DeclutterSession, state_period_s: float | None
) -> ServedDeclutterCell:
    """Declare the cell's four device nodes (the arm and hand behind their own limits)."""
    sim = session.sim
    g = session.cell.gripper
    if not isinstance(g, SoftScoopGripperSpec) or not isinstance(sim.hand, ScoopHand):
        raise ConfigError(
            "a served declutter cell has the SSG (gripper.model: ssg); the parallel jaw runs in `declutter eval` only"
        )
    devices = {
        "arm": LimitedArm(sim.arm, sim.arm.safety, sim.arm.kin.fk),
        "hand": LimitedScoopHand(sim.hand, g.max_effort),
        "camera": sim.camera,
        "ft": sim.ft,
    }
    served = ServedDeclutterCell(session)
    for name, kind in DECLUTTER_DEVICES.items():
        served.nodes[name] = DeviceNode(
            zs, cell_id, name, kind, devices[name], state_period_s if kind != "depth_camera" else None
        )
    return served


def run_declutter_sim_process(
    path: Path,
    cell_id: str | None,
    listen: list[str] | None,
    gui: bool,
    seed: int | None,
    objects: dict[str, GraspObject],
    case: list[PlacedEntry],
    realtime: float | None = None,
    say: Callable[[str], None] = print,
    zenoh_config: str | None = None,
    connect: list[str] | None = None,
) -> int:
    """Serve a declutter cell with ``case`` on its table until SIGINT/SIGTERM."""
    cell = load_cell_file(path)
    cid = cell_id or cell.cell_id
    z = cell.zenoh.with_endpoints(listen, connect, zenoh_config)
    session = DeclutterSession(cell, objects, seed=seed or 0, gui=gui)
    session.place_scene(case)
    session.sim.world.pace_to_wall_clock(realtime)
    with zenoh.open(make_zenoh_config(z)) as zs:
        served = serve_declutter_cell(zs, cid, session, z.state_period_s)
        where = (
            ", ".join(z.listen) if z.listen else "loopback only (no --listen: an ephemeral port on 127.0.0.1)"
        )
        say(
            f"scoopcell sim: declutter cell {cid!r} with {session.objects_left} objects serving arm, hand, camera, ft on {where}{_pace(realtime)}"
        )
        return _serve_until_signalled(served, session)
