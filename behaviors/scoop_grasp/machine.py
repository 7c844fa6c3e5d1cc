"""The scoop grasp's machine as data (thesis ch. 3.2.3): perceive → plan → set_fingers → orient →
approach → slide → flex → cage → lift → carry → release, each state ending in an outcome trigger;
any failure goes to ``retreat`` and then ``failed``.
"""

from __future__ import annotations

import itertools
from typing import Any

from scoopcell.behaviors.grasp_order import order_machine, outcomes_in

STATES = [
    "perceive",
    "plan",
    "set_fingers",
    "orient",
    "approach",
    "slide",
    "flex",
    "cage",
    "lift",
    "carry",
    "release",
    "retreat",
    "done",
    "failed",
]


_CHAIN = [*STATES[:11], "done"]


SCOOP_GRASP_MACHINE: dict[str, Any] = {
    "states": STATES,
    "initial": "perceive",
    "transitions": [
        *({"trigger": "succeeded", "source": a, "dest": b} for a, b in itertools.pairwise(_CHAIN)),
        {"trigger": "failed", "source": ["perceive", "plan"], "dest": "failed"},
        {"trigger": "timed_out", "source": ["perceive", "plan"], "dest": "failed"},
        {"trigger": "failed", "source": _CHAIN[2:11], "dest": "retreat"},
        {"trigger": "timed_out", "source": _CHAIN[2:11], "dest": "retreat"},
        {"trigger": "succeeded", "source": "retreat", "dest": "failed"},
        {"trigger": "failed", "source": "retreat", "dest": "failed"},
        {"trigger": "timed_out", "source": "retreat", "dest": "failed"},
    ],
}


# An order of grasps under the cell machine (``behaviors.grasp_order``): where a single grasp
# ends (done, failed) the order goes to ``next``, which takes the following line (``more``) or
# ends the task (the cell's ``finished``).
SCOOP_GRASP_ORDER_MACHINE: dict[str, Any] = order_machine(SCOOP_GRASP_MACHINE)
# Nothing held, nothing pressed on: a pause takes effect here (a resume starts the line again
# at ``perceive``; between two lines, the pause comes at the next line's ``perceive``).
SAFE_STATES = ("perceive", "plan")


def outcomes_from(state: str) -> tuple[str, ...]:
    """The outcome triggers the order machine accepts in ``state`` (``next``: more, finished)."""
    return outcomes_in(SCOOP_GRASP_ORDER_MACHINE, state)
