"""The primitives grasp's machine as data (thesis ch. 4.3.1): perceive → choose (the object's
class, the primitive's pre-grasp and path by GMR) → set_fingers → approach → flex (until the
fingers touch) → close_scoop → lift → level (the scoop turned perpendicular to gravity) →
carry → release; a failure before the hand moves ends the grasp, any later one goes to
``retreat`` first."""

from __future__ import annotations

from typing import Any

from scoopcell.behaviors.grasp_order import chain_machine, order_machine, outcomes_in

PRIMITIVE_GRASP_MACHINE: dict[str, Any] = chain_machine(
    [
        "perceive",
        "choose",
        "set_fingers",
        "approach",
        "flex",
        "close_scoop",
        "lift",
        "level",
        "carry",
        "release",
    ],
    before_moving=2,
)
STATES: list[str] = PRIMITIVE_GRASP_MACHINE["states"]
PRIMITIVES_ORDER_MACHINE: dict[str, Any] = order_machine(PRIMITIVE_GRASP_MACHINE)
SAFE_STATES = ("perceive", "choose")  # nothing held: a pause takes effect here


def outcomes_from(state: str) -> tuple[str, ...]:
    """The outcome triggers the order machine accepts in ``state``."""
    return outcomes_in(PRIMITIVES_ORDER_MACHINE, state)
