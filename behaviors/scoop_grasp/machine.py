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
