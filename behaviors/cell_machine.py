"""The cell-level state machine (idle, homing, running, paused, fault, estopped, done) as data,
with the task's machine nested in ``running`` (transitions' hierarchical machine: states like
``running_scan``), and the rules a supervisor relies on: pause takes effect at the next safe
point, abort and estop are accepted from any working state, estop stops the arm at once, and a
command that does not fit the current state is refused with the reason and changes nothing.

The machine is the rulebook (``cell_machine(task_machine)``, a transitions config); ``CellController`` is the
model that holds the behaviour. It never blocks: the executor of the task reports ``homed``,
``safe_point``, ``finished``, ``fault`` and the task states' outcomes as its work progresses.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from enum import StrEnum
from typing import Any

from transitions import MachineError
from transitions.extensions import LockedHierarchicalMachine

from scoopcell.behaviors.autonomy import OperatorGate

EventSink = Callable[[dict[str, Any]], None]
WORKING = ["homing", "running", "paused", "recovering"]


class CellState(StrEnum):
    """The cell machine's own states (a task's states are nested in ``RUNNING``: ``running_scan``)."""

    IDLE = "idle"
    HOMING = "homing"
    RUNNING = "running"
    PAUSED = "paused"
    ABORTING = "aborting"
    RECOVERING = "recovering"
    FAULT = "fault"
    ESTOPPED = "estopped"
    DONE = "done"


TaskMachine = dict[str, Any]  # a system's machine as transitions config: states, initial, transitions


def cell_machine(task_machine: TaskMachine) -> dict[str, Any]:
    """The cell machine with ``task_machine`` (the system's) nested in ``running``."""
    return {
        **_CELL_MACHINE,
        "states": [
            {"name": "running", **task_machine} if s == "running" else s for s in _CELL_MACHINE["states"]
        ],
    }


_CELL_MACHINE: dict[str, Any] = {
    "states": [
        "idle",
        "homing",
        "running",
        "paused",
        "aborting",
        "recovering",
        "fault",
        "estopped",
        "done",
    ],
    "initial": "idle",
    "transitions": [
        {"trigger": "start", "source": ["idle", "done"], "dest": "homing"},
        {"trigger": "homed", "source": "homing", "dest": "running"},
        # Pause is a request; it takes effect at the task's next safe point.
        {"trigger": "pause", "source": ["homing", "running"], "dest": None, "after": "_request_pause"},
        {"trigger": "safe_point", "source": "running", "dest": "paused", "conditions": "pause_requested"},
        {"trigger": "safe_point", "source": "running", "dest": None},  # nothing waits for it
        {"trigger": "resume", "source": "paused", "dest": "running"},  # re-homes and re-scans
        {"trigger": "resume", "source": ["fault", "estopped"], "dest": "recovering"},
        {"trigger": "recovered", "source": "recovering", "dest": "running"},
        {"trigger": "finished", "source": "running", "dest": "done"},
        {"trigger": "abort", "source": [*WORKING, "fault"], "dest": "aborting"},
        {"trigger": "stopped", "source": "aborting", "dest": "idle"},
        {"trigger": "estop", "source": "*", "dest": "estopped"},
        {"trigger": "fault", "source": WORKING, "dest": "fault"},
        {"trigger": "reset", "source": ["estopped", "fault", "done"], "dest": "idle"},
    ],
}

SUPERVISOR_VERBS = ("start", "pause", "resume", "abort", "estop", "reset", "confirm")


@dataclass(frozen=True)
class CommandReply:
    """What a supervisor gets back: ``{"ok", "error", "state"}``."""

    ok: bool
    error: str | None
    state: str


class CellController:
    """The model of ``cell_machine(task_machine)``: stops the arm on estop, abort and fault (the gripper keeps
    holding), and reports every transition as an event. Thread-safe: commands may come from
    any thread. ``gate`` is where a transition waits for an operator's ``confirm``;
    ``last_task_state`` the task state the cell was last in (what a fault interrupted)."""

    # Set on the model by transitions' machine (declared for the type checker only).
    state: str
    trigger: Callable[[str], bool]

    def __init__(
        self, stop_arm: Callable[[], None], task_machine: TaskMachine, on_event: EventSink | None = None
    ) -> None:
        """``task_machine``: the system's machine (``TRAY_MACHINE``, …), nested in ``running``."""
        self._stop_arm = stop_arm
        self.on_event: EventSink = on_event or (lambda event: None)  # replaceable, e.g. per run
        self.pause_requested = False
        self.fault_reason: str | None = None
        self.last_task_state: str | None = None
        self.gate = OperatorGate()
        self._last_reported: str | None = None
        self.machine = LockedHierarchicalMachine(
            model=self,
            **cell_machine(task_machine),
            auto_transitions=False,
            queued=True,
            after_state_change="_report",
        )

    # -- callbacks (quick; nothing here blocks) ----------------------------------------
    def on_enter_estopped(self, *args: Any, **kwargs: Any) -> None:
        self._stop_arm()

    def on_enter_aborting(self, *args: Any, **kwargs: Any) -> None:
        self._stop_arm()

    def on_enter_fault(self, *args: Any, **kwargs: Any) -> None:
        self._stop_arm()

    def on_exit_fault(self, *args: Any, **kwargs: Any) -> None:
        self.fault_reason = None

    def on_enter_paused(self, *args: Any, **kwargs: Any) -> None:
        self.pause_requested = False

    def on_enter_done(self, *args: Any, **kwargs: Any) -> None:
        self.pause_requested = False  # the task ended before a safe point came: nothing to pause

    def on_enter_idle(self, *args: Any, **kwargs: Any) -> None:
        self.pause_requested = False

    def _request_pause(self, *args: Any, **kwargs: Any) -> None:
        self.pause_requested = True
        self.on_event({"kind": "pause_requested", "state": self.state_name})

    def _report(self, *args: Any, **kwargs: Any) -> None:
        state = self.state_name
        if state.startswith("running_"):
            self.last_task_state = state.split("_", 1)[1]
        elif state not in ("paused",):
            self.gate.cancel()  # a transition waiting for an operator is preempted with its state
        if state != self._last_reported:  # internal transitions (pause, safe_point) are not moves
            self._last_reported = state
            self.on_event({"kind": "transition", "state": state})

    # -- the typed face of transitions' dynamic attributes --------------------------------
    @property
    def state_name(self) -> str:
        """The current state's full name (``running_scan`` inside the task's ``scan``)."""
        return str(self.state)

    def fire(self, trigger: str) -> bool:
        """Fire one of the machine's triggers (a task outcome, ``homed``, ``stopped``, …);
        False or MachineError when it does not fit the state."""
        return bool(self.trigger(trigger))

    # -- queries ------------------------------------------------------------------------
    @property
    def working(self) -> bool:
        """True while the task's machine runs (``running`` or one of its states)."""
        return self.state_name.startswith("running")

    @property
    def task_state(self) -> str | None:
        """The nested task state (``scan`` of ``running_scan``), None outside ``running``."""
        s = self.state_name
        return s.split("_", 1)[1] if s.startswith("running_") else None

    # -- the supervisor's entry point -------------------------------------------------------
    def raise_fault(self, reason: str) -> bool:
        """Put the cell in fault (the arm stops) from any working state; False if it was not
        working (a fault while idle or estopped changes nothing)."""
        st = self.state_name
        if not (st.startswith("running") or st in ("homing", "paused", "recovering")):
            return False
        self.fault_reason = reason
        try:
            return self.fire("fault")
        except MachineError:
            return False

    def command(self, verb: str, override: str | None = None) -> CommandReply:
        """Apply a supervisor verb; refused (ok False, reason, state unchanged) when it does
        not fit the current state or is not a supervisor verb. ``confirm`` answers the
        transition waiting at the operator gate (``override``: take that outcome instead)."""
        before = self.state_name
        if verb not in SUPERVISOR_VERBS:
            return CommandReply(
                False, f"unknown command {verb!r} (known: {', '.join(SUPERVISOR_VERBS)})", before
            )
        if verb == "confirm":
            try:
                self.gate.confirm(override)
            except ValueError as e:
                return CommandReply(False, str(e), before)
            return CommandReply(True, None, before)
        if verb == "pause" and self.pause_requested:
            return CommandReply(False, "a pause is already requested", before)
        try:
            ok = self.fire(verb)
        except MachineError:
            return CommandReply(False, f"cannot {verb} while {_plain(before)}", before)
        if ok is False:
            return CommandReply(False, f"cannot {verb} while {_plain(before)}", before)
        return CommandReply(True, None, self.state_name)


def _plain(state: str) -> str:
    return "running" if str(state).startswith("running") else str(state)
