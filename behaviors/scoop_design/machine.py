"""The SoftHand's top grasp beside a wall as data (thesis ch. 6.3.3): perceive (the object and
the wall) → plan (the hand pose: ``planners.scoop_design.hand_pose``, with its scoop or bare)
→ approach (above, backed off the wall) → descend (guarded: the digits or the scoop may meet
the object or the wall first) → close (the synergy) → lift → carry → release; a failure before
the hand moves ends the grasp, any later one goes to ``retreat`` first."""

from __future__ import annotations

import itertools
from typing import Any

STATES = [
    "perceive",
    "plan",
    "approach",
    "descend",
    "close",
    "lift",
    "carry",
    "release",
    "retreat",
    "done",
    "failed",
]
_CHAIN = [*STATES[:8], "done"]
_MOVING = _CHAIN[2:8]

TOP_GRASP_MACHINE: dict[str, Any] = {
    "states": STATES,
    "initial": "perceive",
    "transitions": [
        *({"trigger": "succeeded", "source": a, "dest": b} for a, b in itertools.pairwise(_CHAIN)),
        {"trigger": "failed", "source": ["perceive", "plan"], "dest": "failed"},
        {"trigger": "timed_out", "source": ["perceive", "plan"], "dest": "failed"},
        {"trigger": "failed", "source": _MOVING, "dest": "retreat"},
        {"trigger": "timed_out", "source": _MOVING, "dest": "retreat"},
        {"trigger": "succeeded", "source": "retreat", "dest": "failed"},
        {"trigger": "failed", "source": "retreat", "dest": "failed"},
        {"trigger": "timed_out", "source": "retreat", "dest": "failed"},
    ],
}
SAFE_STATES = ("perceive", "plan")  # nothing held: a pause takes effect here
