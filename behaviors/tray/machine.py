"""The tray-assembly machine of thesis ch. 8.3.1 as data: home → above the source → scan →
choose a strategy → pick → lift → transfer → place → next item or done.

Every state that waits on the world ends with an explicit outcome trigger: ``succeeded``,
``failed`` or ``timed_out`` (a preempted state ends by the cell leaving ``running``: abort,
estop, fault). A failed or timed-out pick goes back ``home`` for a retry; the executor counts
retries and records an item as not done when they run out. The machine is nested in the cell
machine's ``running`` state (``behaviors.cell_machine``).
"""

from __future__ import annotations

from typing import Any

OUTCOMES = ("succeeded", "failed", "timed_out")

# States in which nothing is held and nothing presses on anything: pause takes effect here.
SAFE_STATES = ("home", "approach", "scan", "choose", "next")

TRAY_MACHINE: dict[str, Any] = {
    "states": ["home", "approach", "scan", "choose", "pick", "lift", "transfer", "place", "next"],
    "initial": "home",
    "transitions": [
        {"trigger": "succeeded", "source": "home", "dest": "approach"},
        {"trigger": "succeeded", "source": "approach", "dest": "scan"},
        {"trigger": "failed", "source": "approach", "dest": "next"},  # the source is out of reach
        {"trigger": "succeeded", "source": "scan", "dest": "choose"},
        {"trigger": "failed", "source": "scan", "dest": "next"},  # nothing (more) to see
        {"trigger": "succeeded", "source": "choose", "dest": "pick"},
        {"trigger": "failed", "source": "choose", "dest": "next"},  # no strategy fits
        {"trigger": "succeeded", "source": "pick", "dest": "lift"},
        {"trigger": "succeeded", "source": "lift", "dest": "transfer"},
        {"trigger": "failed", "source": ["pick", "lift"], "dest": "home"},  # retry
        {"trigger": "timed_out", "source": ["home", "approach", "scan", "pick", "lift"], "dest": "home"},
        {"trigger": "succeeded", "source": "transfer", "dest": "place"},
        {"trigger": "succeeded", "source": "place", "dest": "next"},
        {"trigger": "failed", "source": ["transfer", "place"], "dest": "next"},  # the food is lost
        {"trigger": "timed_out", "source": ["transfer", "place"], "dest": "next"},
        {"trigger": "more", "source": "next", "dest": "home"},
    ],
}


def outcomes_from(state: str) -> tuple[str, ...]:
    """The outcome triggers the task machine accepts in ``state`` (``next``: more, finished)."""
    if state == "next":
        return ("more", "finished")
    found = []
    for t in TRAY_MACHINE["transitions"]:
        sources = t["source"] if isinstance(t["source"], list) else [t["source"]]
        if state in sources and t["trigger"] not in found:
            found.append(t["trigger"])
    return tuple(found)
