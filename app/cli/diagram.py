"""``scoopcell diagram``: the cell machine with each system's task machine nested in ``running``
(``cell``: the tray's, ``scoop_grasp``: an order of scoop grasps, ``primitives``: an order of
grasps with learned primitives) as mermaid, drawn by
transitions' HierarchicalGraphMachine."""

from __future__ import annotations

import argparse
from pathlib import Path

from transitions.extensions import HierarchicalGraphMachine

from scoopcell.app.cli.common import EXIT_OK, Subparsers
from scoopcell.behaviors.cell_machine import cell_machine
from scoopcell.behaviors.primitives.machine import PRIMITIVES_ORDER_MACHINE
from scoopcell.behaviors.scoop_grasp.machine import SCOOP_GRASP_ORDER_MACHINE
from scoopcell.behaviors.tray.machine import TRAY_MACHINE

MACHINES = {
    "cell": cell_machine(TRAY_MACHINE),
    "scoop_grasp": cell_machine(SCOOP_GRASP_ORDER_MACHINE),
    "primitives": cell_machine(PRIMITIVES_ORDER_MACHINE),
}


class _Drawing:
    """A bare model for GraphMachine to draw on."""


def mermaid(name: str) -> str:
    """The mermaid ``stateDiagram-v2`` source of machine ``name`` (KeyError naming the known ones)."""
    if name not in MACHINES:
        raise KeyError(f"unknown machine {name!r} (known: {sorted(MACHINES)})")
    model = _Drawing()
    HierarchicalGraphMachine(
        model=model,
        **MACHINES[name],
        auto_transitions=False,
        graph_engine="mermaid",
        title=f"scoopcell {name}",
    )
    return str(model.get_graph().draw(None))  # type: ignore[attr-defined]


def register(sub: Subparsers) -> None:
    """Add ``diagram`` to the command line."""
    dia = sub.add_parser("diagram", help="write the state machines as mermaid")
    dia.add_argument("machine", nargs="?", default="all", choices=["all", *MACHINES])
    dia.add_argument("--markdown", action="store_true", help="wrap each diagram in a ```mermaid fence")
    dia.add_argument("--out", default=None, help="file to write (default: standard output)")
    dia.set_defaults(func=diagram_command)


def diagram_command(args: argparse.Namespace) -> int:
    """Write the diagrams."""
    names = list(MACHINES) if args.machine == "all" else [args.machine]
    text = "\n".join(f"```mermaid\n{mermaid(n)}\n```" if args.markdown else mermaid(n) for n in names)
    if args.out:
        Path(args.out).write_text(text + "\n", encoding="utf-8")
    else:
        print(text)
    return EXIT_OK
