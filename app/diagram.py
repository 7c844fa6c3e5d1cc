"""``scoopcell diagram``: the cell's state machines as mermaid, drawn by transitions'
HierarchicalGraphMachine (the tray machine appears nested in ``running``)."""

from __future__ import annotations

from transitions.extensions import HierarchicalGraphMachine

from behaviors.cell_machine import CELL_MACHINE

MACHINES = {"cell": CELL_MACHINE}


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
