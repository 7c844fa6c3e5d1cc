"""An order of Soft ScoopGripper grasps under the cell controller, for any system whose single
grasp is a machine as data over an arm and the SSG (the scoop grasp of ch. 3, the primitives of
ch. 4): each line runs the grasp's states nested in the cell machine's ``running`` on the
shared state runner (``behaviors.engine``), so pause (at the grasp's safe states or between
grasps), abort, estop, faults, recovery and operator gates work as for every system.

A system gives its grasp machine (states ending in ``done`` and ``failed``), the states where
a pause may take effect, and a factory that makes the grasp of one line; ``order_machine``
derives the order's machine from the grasp's."""

from __future__ import annotations

import contextlib
import itertools
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np

from scoopcell.behaviors.cell_machine import CellController
from scoopcell.behaviors.engine import CheckedDevice, EventSink, RunnerSettings, StateRunner
from scoopcell.devices.errors import DeviceError, DeviceLost, DeviceTimeout
from scoopcell.devices.interfaces import Arm

ARM_MOTIONS = frozenset(
    {"move_joints", "move_to_pose", "move_linear", "guarded_move_linear", "force_move_linear"}
)
HAND_MOTIONS = frozenset({"set_dovetails", "flex_fingers", "extend_fingers", "close_scoop", "open_scoop"})

Handler = Callable[[], tuple[str, str | None]]


class OrderLine(Protocol):
    """One line of an order: it names its object and says what it asks, as the run log shows."""

    object: str

    def as_dict(self) -> dict[str, Any]:
        """The line as the run log shows it."""
        ...


class Grasp(Protocol):
    """One grasp: its states' handlers (each returns the outcome and, when not ``succeeded``,
    why) and its report (``outcome``, ``failed_in``, ``reason``, ``trace``, ``duration_s``)."""

    report: Any

    def handlers(self) -> dict[str, Handler]:
        """Each state's handler."""
        ...


GraspFactory = Callable[[Any, Arm, Any], Grasp]  # (line, checked arm, checked hand)


def chain_machine(chain: list[str], before_moving: int) -> dict[str, Any]:
    """A grasp's machine as data: the states of ``chain`` one after another on ``succeeded``,
    the last to ``done``; a failure (``failed``, ``timed_out``) in the first ``before_moving``
    of them (nothing has moved) ends the grasp in ``failed``, a later one goes to ``retreat``
    first, which ends in ``failed`` whatever its outcome."""
    steps = [*chain, "done"]
    planning, moving = chain[:before_moving], chain[before_moving:]
    return {
        "states": [*chain, "retreat", "done", "failed"],
        "initial": chain[0],
        "transitions": [
            *({"trigger": "succeeded", "source": a, "dest": b} for a, b in itertools.pairwise(steps)),
            {"trigger": "failed", "source": planning, "dest": "failed"},
            {"trigger": "timed_out", "source": planning, "dest": "failed"},
            {"trigger": "failed", "source": moving, "dest": "retreat"},
            {"trigger": "timed_out", "source": moving, "dest": "retreat"},
            {"trigger": "succeeded", "source": "retreat", "dest": "failed"},
            {"trigger": "failed", "source": "retreat", "dest": "failed"},
            {"trigger": "timed_out", "source": "retreat", "dest": "failed"},
        ],
    }


def order_machine(grasp_machine: dict[str, Any]) -> dict[str, Any]:
    """The machine of an order of grasps: where a single grasp ends (done, failed) the order
    goes to ``next``, which takes the following line (``more``) or ends the task (the cell's
    ``finished``)."""

    def to_next(dest: str) -> str:
        return "next" if dest in ("done", "failed") else dest

    return {
        "states": [*(s for s in grasp_machine["states"] if s not in ("done", "failed")), "next"],
        "initial": grasp_machine["initial"],
        "transitions": [
            *({**t, "dest": to_next(t["dest"])} for t in grasp_machine["transitions"]),
            {"trigger": "more", "source": "next", "dest": grasp_machine["initial"]},
        ],
    }


def outcomes_in(machine: dict[str, Any], state: str) -> tuple[str, ...]:
    """The outcome triggers an order machine accepts in ``state`` (``next``: more, finished)."""
    if state == "next":
        return ("more", "finished")
    found: list[str] = []
    for t in machine["transitions"]:
        sources = t["source"] if isinstance(t["source"], list) else [t["source"]]
        if state in sources and t["trigger"] not in found:
            found.append(t["trigger"])
    return tuple(found)


@dataclass
class GraspLineResult:
    """How one line went: ``done`` or ``failed`` (None while it runs), where and why it
    failed, the states it went through with their outcomes, and the grasp's own report (None
    until its grasp starts)."""

    line: Any
    outcome: str | None = None
    failed_in: str | None = None
    reason: str | None = None
    trace: list[tuple[str, str]] = field(default_factory=list)
    report: Any = None

    def as_dict(self) -> dict[str, Any]:
        """As a run log and the state snapshot show it."""
        return {
            **self.line.as_dict(),
            "outcome": self.outcome,
            "failed_in": self.failed_in,
            "reason": self.reason,
        }


@dataclass(frozen=True)
class OrderSettings:
    """The arm's home (rad), whether a fault waits for a supervisor, a time limit for the whole
    order (cell clock, s) and the runner's poll period (s)."""

    home_q_rad: tuple[float, ...]
    wait_in_fault: bool = True
    time_limit_s: float | None = None
    poll_s: float = 0.02


class SsgGraspOrder:
    """The executor of an order of SSG grasps (a ``TaskExecutor`` of ``behaviors.engine``);
    another hand's order names its motions (``hand_motions``) and how it opens (``open_hand``)."""

    hand_motions: frozenset[str] = HAND_MOTIONS

    def __init__(
        self,
        arm: Arm,
        hand: Any,
        lines: list[Any],
        controller: CellController,
        settings: OrderSettings,
        grasp_machine: dict[str, Any],
        safe_states: tuple[str, ...],
        new_grasp: GraspFactory,
        on_event: EventSink | None = None,
        clock: Callable[[], float] = time.monotonic,
        on_progress: Callable[[list[GraspLineResult]], None] | None = None,
        state_event: str = "grasp_state",
    ) -> None:
        """``state_event``: the name of the event each grasp state's outcome is logged under."""
        self.ctl = controller
        self._state_event = state_event
        self.s = settings
        self._emit = on_event or (lambda name, data: None)
        self._clock = clock
        self._on_progress = on_progress or (lambda results: None)
        self._machine = order_machine(grasp_machine)
        self._new = new_grasp
        self._runner = StateRunner(
            controller,
            self,
            RunnerSettings(
                safe_states=frozenset(safe_states),
                wait_in_fault=settings.wait_in_fault,
                time_limit_s=settings.time_limit_s,
                poll_s=settings.poll_s,
            ),
            lambda state: outcomes_in(self._machine, state),
            self._emit,
            clock,
        )
        self.arm: Arm = CheckedDevice(arm, ARM_MOTIONS, self._runner.check, stop=arm.stop)
        self.hand: Any = CheckedDevice(hand, self.hand_motions, self._runner.check)
        self.results = [GraspLineResult(line) for line in lines]
        self._index = 0
        self._t_line = clock()
        self._grasp = self._new_grasp()

    def run(self) -> list[GraspLineResult]:
        """Work the order until the cell rests; each line's result."""
        self._runner.run()
        return self.results

    def _new_grasp(self) -> Grasp:
        i = min(self._index, len(self.results) - 1)
        grasp = self._new(self.results[i].line, self.arm, self.hand)
        self.results[i].report = grasp.report
        return grasp

    # -- the runner's contract ----------------------------------------------------------------
    def handlers(self) -> dict[str, Callable[[], str]]:
        """Each grasp state runs the present line's grasp; ``next`` closes the line."""
        table = {state: self._handler_of(state) for state in self._grasp.handlers()}
        table["next"] = self._next
        return table

    def _handler_of(self, state: str) -> Callable[[], str]:
        return lambda: self._grasp_state(state)

    def _grasp_state(self, state: str) -> str:
        try:
            outcome, why = self._grasp.handlers()[state]()
        except DeviceTimeout:
            raise  # the runner's timed_out: the state times out
        except DeviceLost:
            raise  # a device gone: the cell faults, a supervisor resumes
        except DeviceError as e:  # a refused or blocked motion fails the state (to retreat)
            outcome, why = "failed", f"{type(e).__name__}: {e}"
        result = self.results[self._index]
        result.trace.append((state, outcome))
        self._emit(self._state_event, {"line": self._index, "state": state, "outcome": outcome, "why": why})
        if outcome != "succeeded" and state != "retreat" and result.failed_in is None:
            result.failed_in, result.reason = state, why
        if state == "release" and outcome == "succeeded":
            result.outcome = "done"
        return outcome

    def _next(self) -> str:
        result = self.results[self._index]
        if result.outcome is None:
            result.outcome = "failed"
        result.report = rep = self._grasp.report
        rep.outcome, rep.failed_in, rep.reason, rep.trace = (
            result.outcome,
            result.failed_in,
            result.reason,
            result.trace,
        )
        rep.duration_s = self._clock() - self._t_line
        self._emit("grasp_line_finished", {"line": self._index, **result.as_dict()})
        self._index += 1
        self._on_progress(self.results)
        if self._index >= len(self.results):
            return "finished"
        self._grasp = self._new_grasp()
        self._t_line = self._clock()
        return "more"

    def go_home(self) -> None:
        """To the arm's home configuration (nothing moves when it is there already; the hand is
        set by each grasp's states)."""
        home = np.asarray(self.s.home_q_rad)
        if float(np.max(np.abs(self.arm.joint_state().q_rad - home))) > 1e-3:
            self.arm.move_joints(home)
        self._t_line = self._clock()

    def recover(self) -> None:
        """After a fault or an estop: stop what is left, open the hand, lift clear (8 cm, where
        there is room) and home; the line that was interrupted is grasped again from the start."""
        with contextlib.suppress(DeviceError):
            self.arm.stop()
        self.open_hand()
        up = self.arm.tcp_pose()
        up[2, 3] += 0.08
        with contextlib.suppress(DeviceError):
            self.arm.move_linear(up, 0.1)
        self.arm.move_joints(np.asarray(self.s.home_q_rad))
        if self._index < len(self.results):
            self.results[self._index] = GraspLineResult(self.results[self._index].line)
            self._grasp = self._new_grasp()
        self._emit("recovered", {"line": self._index})

    def open_hand(self) -> None:
        """Open the SSG: its scoop, then its fingers."""
        self.hand.open_scoop()
        self.hand.extend_fingers()

    def safe_stop(self) -> None:
        """On abort: the arm is stopped; the hand stops where it is (it may hold the object)."""
        with contextlib.suppress(DeviceError):
            self.hand.stop()

    def timed_out(self, state: str, error: DeviceTimeout) -> str:
        """A device that timed out fails the state (to ``retreat``, or the line's end)."""
        result = self.results[min(self._index, len(self.results) - 1)]
        if result.failed_in is None:
            result.failed_in, result.reason = state, f"{type(error).__name__}: {error}"
        return "timed_out"


def run_single(order: SsgGraspOrder, controller: CellController) -> Any:
    """Run an order of one line; its grasp's report, ``failed`` where the order was aborted
    before the line ended (a device lost)."""
    result = order.run()[0]
    if result.outcome is None:
        result.report.outcome = "failed"
        result.report.failed_in = result.failed_in or controller.last_task_state
        result.report.reason = result.reason or f"the cell ended {controller.state_name}"
        result.report.trace = result.trace
    return result.report
