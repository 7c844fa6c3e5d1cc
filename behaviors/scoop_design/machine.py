"""The SoftHand's top grasp beside a wall as data (thesis ch. 6.3.3): perceive (the object and
the wall) → plan (the hand pose: ``planners.scoop_design.hand_pose``, with its scoop or bare)
→ approach (above, backed off the wall) → descend (guarded: the digits or the scoop may meet
the object or the wall first) → close (the synergy) → lift → carry → release; a failure before
the hand moves ends the grasp, any later one goes to ``retreat`` first."""

from __future__ import annotations

from typing import Any

from scoopcell.behaviors.grasp_order import chain_machine

TOP_GRASP_MACHINE: dict[str, Any] = chain_machine(
    ["perceive", "plan", "approach", "descend", "close", "lift", "carry", "release"], before_moving=2
)
STATES: list[str] = TOP_GRASP_MACHINE["states"]
SAFE_STATES = ("perceive", "plan")  # nothing held: a pause takes effect here
