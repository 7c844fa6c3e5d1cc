"""The scoop grasp's machine as data (thesis ch. 3.2.3): perceive → plan → set_fingers → orient →
approach → slide → flex → cage → lift → carry → release, each state ending in an outcome trigger;
any failure goes to ``retreat`` and then ``failed``.
"""

from __future__ import annotations

from typing import Any

from scoopcell.behaviors.grasp_order import chain_machine, order_machine, outcomes_in

SCOOP_GRASP_MACHINE: dict[str, Any] = chain_machine(
    [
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
    ],
    before_moving=2,
)
STATES: list[str] = SCOOP_GRASP_MACHINE["states"]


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
