"""One decluttering action as a machine as data (thesis ch. 5): perceive (the heightmap;
``cleared`` when nothing is left on the table) → decide (the policy's action) → act (the
primitive) → release (over the bin when the hand says it holds, else where it is) → home;
a refused or failed move in ``act`` goes to ``retreat`` first. An order of actions is the
shared SSG order's machine (``behaviors.grasp_order.order_machine``)."""

from __future__ import annotations

import itertools
from typing import Any

from scoopcell.behaviors.grasp_order import order_machine, outcomes_in

STATES = ["perceive", "decide", "act", "release", "home", "retreat", "done", "failed"]
_CHAIN = ["perceive", "decide", "act", "release", "home", "done"]

DECLUTTER_ACTION_MACHINE: dict[str, Any] = {
    "states": STATES,
    "initial": "perceive",
    "transitions": [
        *({"trigger": "succeeded", "source": a, "dest": b} for a, b in itertools.pairwise(_CHAIN)),
        {"trigger": "cleared", "source": "perceive", "dest": "done"},
        {"trigger": "failed", "source": ["perceive", "decide"], "dest": "failed"},
        {"trigger": "timed_out", "source": ["perceive", "decide"], "dest": "failed"},
        {"trigger": "failed", "source": ["act", "release", "home"], "dest": "retreat"},
        {"trigger": "timed_out", "source": ["act", "release", "home"], "dest": "retreat"},
        {"trigger": "succeeded", "source": "retreat", "dest": "failed"},
        {"trigger": "failed", "source": "retreat", "dest": "failed"},
        {"trigger": "timed_out", "source": "retreat", "dest": "failed"},
    ],
}
DECLUTTER_ORDER_MACHINE: dict[str, Any] = order_machine(DECLUTTER_ACTION_MACHINE)
SAFE_STATES = ("perceive", "decide")  # the hand is home and empty: a pause takes effect here


def outcomes_from(state: str) -> tuple[str, ...]:
    """The outcome triggers the order machine accepts in ``state``."""
    return outcomes_in(DECLUTTER_ORDER_MACHINE, state)
