"""The primitives grasp's machine as data (thesis ch. 4.3.1): perceive → choose (the object's
class, the primitive's pre-grasp and path by GMR) → set_fingers → approach → flex (until the
fingers touch) → close_scoop → lift → level (the scoop turned perpendicular to gravity) →
carry → release; a failure before the hand moves ends the grasp, any later one goes to
``retreat`` first."""

from __future__ import annotations

import itertools
from typing import Any

from scoopcell.behaviors.grasp_order import order_machine, outcomes_in

STATES = [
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
    "retreat",
    "done",
    "failed",
]
_CHAIN = [*STATES[:10], "done"]
_MOVING = _CHAIN[2:10]

PRIMITIVE_GRASP_MACHINE: dict[str, Any] = {
    "states": STATES,
    "initial": "perceive",
    "transitions": [
        *({"trigger": "succeeded", "source": a, "dest": b} for a, b in itertools.pairwise(_CHAIN)),
        {"trigger": "failed", "source": ["perceive", "choose"], "dest": "failed"},
        {"trigger": "timed_out", "source": ["perceive", "choose"], "dest": "failed"},
        {"trigger": "failed", "source": _MOVING, "dest": "retreat"},
        {"trigger": "timed_out", "source": _MOVING, "dest": "retreat"},
        {"trigger": "succeeded", "source": "retreat", "dest": "failed"},
        {"trigger": "failed", "source": "retreat", "dest": "failed"},
        {"trigger": "timed_out", "source": "retreat", "dest": "failed"},
    ],
}
PRIMITIVES_ORDER_MACHINE: dict[str, Any] = order_machine(PRIMITIVE_GRASP_MACHINE)
SAFE_STATES = ("perceive", "choose")  # nothing held: a pause takes effect here


def outcomes_from(state: str) -> tuple[str, ...]:
    """The outcome triggers the order machine accepts in ``state``."""
    return outcomes_in(PRIMITIVES_ORDER_MACHINE, state)
