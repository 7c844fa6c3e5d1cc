"""The scoop grasp's machine as data (thesis ch. 3.2.3): perceive → plan → set_fingers → orient →
approach → slide → flex → cage → lift → carry → release, each state ending in an outcome trigger;
any failure goes to ``retreat`` and then ``failed``.
"""

from __future__ import annotations

import itertools
from typing import Any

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


def _to_next(dest: str) -> str:
    return "next" if dest in ("done", "failed") else dest


# An order of grasps under the cell machine: each line runs the grasp's states; where a single
# grasp ends (done, failed) the order goes to ``next``, which takes the following line
# (``more``) or ends the task (the cell's ``finished``).
SCOOP_GRASP_ORDER_MACHINE: dict[str, Any] = {
    "states": [*(s for s in STATES if s not in ("done", "failed")), "next"],
    "initial": "perceive",
    "transitions": [
        *({**t, "dest": _to_next(t["dest"])} for t in SCOOP_GRASP_MACHINE["transitions"]),
        {"trigger": "more", "source": "next", "dest": "perceive"},
    ],
}
# Nothing held, nothing pressed on: a pause takes effect here (a resume starts the line again
# at ``perceive``; between two lines, the pause comes at the next line's ``perceive``).
SAFE_STATES = ("perceive", "plan")


def outcomes_from(state: str) -> tuple[str, ...]:
    """The outcome triggers the order machine accepts in ``state`` (``next``: more, finished)."""
    if state == "next":
        return ("more", "finished")
    found: list[str] = []
    for t in SCOOP_GRASP_ORDER_MACHINE["transitions"]:
        sources = t["source"] if isinstance(t["source"], list) else [t["source"]]
        if state in sources and t["trigger"] not in found:
            found.append(t["trigger"])
    return tuple(found)
