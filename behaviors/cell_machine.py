"""The cell-level state machine (idle, homing, running, paused, fault, estopped, done) as data,
with the rules a supervisor relies on: pause takes effect at the next safe point, abort and
estop are accepted from any working state, estop stops the arm at once, and a command that does
not fit the current state is refused with the reason and changes nothing.

The machine is the rulebook (``CELL_MACHINE``, a transitions config); ``CellController`` is the
model that holds the behaviour. It never blocks: the task's machine reports ``homed``,
``safe_point``, ``finished`` and ``fault`` as its own work progresses.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from transitions import Machine, MachineError

EventSink = Callable[[dict[str, Any]], None]
WORKING = ["homing", "running", "pausing", "paused"]

CELL_MACHINE: dict[str, Any] = {
    "states": ["idle", "homing", "running", "pausing", "paused", "aborting", "fault", "estopped", "done"],
    "initial": "idle",
    "transitions": [
        {"trigger": "start", "source": "idle", "dest": "homing"},
        {"trigger": "homed", "source": "homing", "dest": "running"},
        {"trigger": "pause", "source": "running", "dest": "pausing"},
        {"trigger": "safe_point", "source": "pausing", "dest": "paused"},
        {"trigger": "safe_point", "source": "running", "dest": None},  # nothing waits for it
        {"trigger": "resume", "source": "paused", "dest": "running"},
        {"trigger": "finished", "source": ["running", "pausing"], "dest": "done"},
        {"trigger": "abort", "source": [*WORKING, "fault"], "dest": "aborting"},
        {"trigger": "stopped", "source": "aborting", "dest": "idle"},
        {"trigger": "estop", "source": "*", "dest": "estopped"},
        {"trigger": "fault", "source": WORKING, "dest": "fault"},
        {"trigger": "reset", "source": ["estopped", "fault", "done"], "dest": "idle"},
    ],
}

SUPERVISOR_VERBS = ("start", "pause", "resume", "abort", "estop", "reset")


@dataclass(frozen=True)
class CommandReply:
    """What a supervisor gets back: ``{"ok", "error", "state"}``."""

    ok: bool
    error: str | None
    state: str


class CellController:
    """The model of ``CELL_MACHINE``: stops the arm on estop and abort, and reports every
    transition as an event."""

    def __init__(self, stop_arm: Callable[[], None], on_event: EventSink | None = None) -> None:
        self._stop_arm = stop_arm
        self._emit = on_event or (lambda event: None)
        self.machine = Machine(
            model=self,
            **CELL_MACHINE,
            auto_transitions=False,
            queued=True,
            after_state_change="_report",
        )

    # -- callbacks (quick; nothing here blocks) ----------------------------------------
    def on_enter_estopped(self, *args: Any, **kwargs: Any) -> None:
        self._stop_arm()

    def on_enter_aborting(self, *args: Any, **kwargs: Any) -> None:
        self._stop_arm()

    def _report(self, *args: Any, **kwargs: Any) -> None:
        self._emit({"kind": "transition", "state": self.state})

    # -- the supervisor's entry point -------------------------------------------------------
    def command(self, verb: str) -> CommandReply:
        """Apply a supervisor verb; refused (ok False, reason, state unchanged) when it does
        not fit the current state or is not a supervisor verb."""
        before = self.state  # type: ignore[attr-defined]
        if verb not in SUPERVISOR_VERBS:
            return CommandReply(
                False, f"unknown command {verb!r} (known: {', '.join(SUPERVISOR_VERBS)})", before
            )
        try:
            self.trigger(verb)  # type: ignore[attr-defined]
        except MachineError:
            return CommandReply(False, f"cannot {verb} while {before}", before)
        return CommandReply(True, None, self.state)  # type: ignore[attr-defined]
