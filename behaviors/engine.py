"""The state runner every system's executor runs on: it drives the cell machine
(``behaviors.cell_machine``) with the system's task machine nested in ``running``.

One handler contract: a task executor gives a table ``state name → handler``; a handler does
the state's work over the device interfaces and returns the outcome trigger to take
(``succeeded``, ``failed``, ``timed_out``, or what the task machine defines, e.g. ``more``;
``finished`` ends the task). The runner dispatches by that table, lets a state's outcome wait
at the operator gate when the autonomy policy asks, takes pause at the task's safe states,
and preempts a state whose cell left ``running`` (abort, estop, fault): every motion a skill
sends goes through ``CheckedDevice``, which raises ``Preempted`` once the cell is no longer
working. A device error the task does not handle puts the cell in fault, where it waits for
a supervisor's resume or abort (or aborts at once without a supervisor).
"""

from __future__ import annotations

import contextlib
import threading
import time
from collections.abc import Callable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

import numpy as np
from transitions import MachineError

from scoopcell.behaviors.autonomy import AutonomyPolicy, GateRequest
from scoopcell.behaviors.cell_machine import CellController, CellState
from scoopcell.devices.errors import DeviceError, DeviceTimeout, MotionBlocked
from scoopcell.devices.interfaces import MoveResult

EventSink = Callable[[str, dict[str, Any]], None]
Handler = Callable[[], str]
FINISHED = "finished"  # the outcome that ends the task: the cell goes to done


class Preempted(Exception):
    """The cell left ``running`` (abort, estop, fault) while a state was working."""


class CheckedDevice:
    """A device as the skills get it: before every motion in ``motions``, ``check`` runs (it
    raises Preempted when the cell has left its working states), so a skill halfway through
    its sequence sends nothing more once the cell is in fault, aborting or estopped.

    With ``stop`` (the device's own stop), a watcher runs ``check`` every ``WATCH_PERIOD_S``
    while a motion call is in flight and calls ``stop`` each time it fails, until the call
    returns. That closes the gap between the check and the motion reaching the device: an
    estop's stop that arrives before the motion starts would otherwise be forgotten by it,
    and the motion would run to its end in an estopped cell."""

    # s between the watcher's checks: a simulated arm runs a 2 s move in ~25 ms of wall time
    # on a fast machine, so a slower watch let such a move finish in an estopped cell
    WATCH_PERIOD_S = 0.005

    def __init__(
        self,
        device: Any,
        motions: frozenset[str],
        check: Callable[[], None],
        stop: Callable[[], None] | None = None,
    ) -> None:
        self._device, self._motions, self._check, self._stop = device, motions, check, stop

    def __getattr__(self, name: str) -> Any:
        attr = getattr(self._device, name)
        if name not in self._motions:
            return attr

        def checked(*args: Any, **kwargs: Any) -> Any:
            self._check()
            if self._stop is None:
                return attr(*args, **kwargs)
            with self._stopping_when_preempted(self._stop):
                return attr(*args, **kwargs)

        return checked

    @contextlib.contextmanager
    def _stopping_when_preempted(self, stop: Callable[[], None]) -> Iterator[None]:
        """While the body runs: stop the device whenever ``check`` says the cell left its
        working states (a device error on that stop is ignored: the call's own result tells)."""
        finished = threading.Event()

        def watch() -> None:
            while True:
                try:
                    self._check()
                except Preempted:
                    with contextlib.suppress(DeviceError):
                        stop()
                if finished.wait(self.WATCH_PERIOD_S):
                    return

        watcher = threading.Thread(target=watch, name="checked-device-watch", daemon=True)
        watcher.start()
        try:
            yield
        finally:
            finished.set()
            watcher.join()


class TaskExecutor(Protocol):
    """What a system gives the runner (see the module doc)."""

    def handlers(self) -> Mapping[str, Handler]:
        """Every task state's handler."""
        ...

    def go_home(self) -> None:
        """The cell's ``homing``: to a safe start."""
        ...

    def recover(self) -> None:
        """The cell's ``recovering`` (after a fault or an estop): make the cell safe again."""
        ...

    def safe_stop(self) -> None:
        """On abort: the arm is stopped; leave the hand as it is safest."""
        ...

    def timed_out(self, state: str, error: DeviceTimeout) -> str:
        """The outcome of ``state`` when a device call in it timed out."""
        ...


@dataclass(frozen=True)
class RunnerSettings:
    """How the runner behaves: the task's safe states (pause takes effect there), whether a
    fault waits for a supervisor, a time limit for the whole task (cell clock, s), the
    operator gates, and the poll period while paused or in fault (s)."""

    safe_states: frozenset[str] = frozenset()
    wait_in_fault: bool = False
    time_limit_s: float | None = None
    autonomy: AutonomyPolicy = field(default_factory=AutonomyPolicy)
    poll_s: float = 0.02


class StateRunner:
    """Runs a task executor on the cell machine until it rests: ``done``, ``idle`` (after an
    abort) or ``estopped`` (without a supervisor)."""

    def __init__(
        self,
        controller: CellController,
        task: TaskExecutor,
        settings: RunnerSettings,
        outcomes_from: Callable[[str], tuple[str, ...]],
        on_event: EventSink | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        """``outcomes_from(state)``: the outcomes an operator may choose instead at a gate."""
        self.ctl = controller
        self.task = task
        self.s = settings
        self._outcomes_from = outcomes_from
        self._emit = on_event or (lambda name, data: None)
        self._clock = clock
        self._handlers: dict[str, Handler] = {}

    def check(self, result: MoveResult | None = None) -> None:
        """Raise Preempted when the cell left running (or a motion was stopped under it);
        MotionBlocked when a motion ended short of its goal."""
        st = self.ctl.state_name
        if not (st.startswith(CellState.RUNNING) or st in (CellState.HOMING, CellState.RECOVERING)):
            raise Preempted(st)
        if result is not None and result.status == "stopped":
            raise Preempted("motion stopped")
        if result is not None and result.status == "blocked":
            raise MotionBlocked(
                f"the arm stopped {np.round(result.T_world_tcp[:3, 3], 3).tolist()} short of its goal"
            )

    def run(self) -> str:
        """Drive the machine until it rests; the cell's final state."""
        t_start = self._clock()
        self._handlers = dict(self.task.handlers())
        if self.ctl.state_name == CellState.IDLE:
            self.ctl.command("start")
        while True:
            state = self.ctl.state_name
            if state in (CellState.DONE, CellState.IDLE) or (
                state == CellState.ESTOPPED and not self.s.wait_in_fault
            ):
                return state
            if self._not_working(state, t_start):
                continue
            try:
                self._step(state)
            except Preempted as e:
                # The state's fourth outcome: the cell left running under it (abort, estop).
                self._emit("preempted", {"state": state, "by": str(e)})
            except DeviceError as e:
                # A device lost or refusing a motion the task needs: the cell waits in fault.
                self._emit("fault", {"state": state, "error": f"{type(e).__name__}: {e}"})
                self.ctl.raise_fault(f"{type(e).__name__}: {e}")  # unless already there (or stopped)

    def _not_working(self, state: str, t_start: float) -> bool:
        """Handle the states where no task work runs; True when this turn is spent."""
        if state == CellState.ABORTING:
            self.task.safe_stop()
            with contextlib.suppress(MachineError):  # an estop came first: it stays there
                self.ctl.fire("stopped")
        elif state == CellState.FAULT and not self.s.wait_in_fault:
            self._emit("aborted", {"reason": "fault with no supervisor to resume"})
            self.ctl.command("abort")
        elif state in (CellState.PAUSED, CellState.FAULT, CellState.ESTOPPED):
            time.sleep(self.s.poll_s)
        elif self.s.time_limit_s is not None and self._clock() - t_start > self.s.time_limit_s:
            self._emit("aborted", {"reason": f"the task took longer than {self.s.time_limit_s:.0f} s"})
            self.ctl.command("abort")
        else:
            return False
        return True

    def _fire(self, trigger: str) -> None:
        """Fire ``trigger``; Preempted when a supervisor's command moved the cell out from
        under it (an abort between this state's work and its outcome), not a controller error."""
        try:
            self.ctl.fire(trigger)
        except MachineError:
            self.check()  # raises Preempted when the cell has left its working states
            raise

    def _step(self, state: str) -> None:
        if state == CellState.HOMING:
            self.task.go_home()
            self._fire("homed")
        elif state == CellState.RECOVERING:
            self.task.recover()
            self._fire("recovered")
        else:
            self._run_task_state(self.ctl.task_state or "")

    def _run_task_state(self, name: str) -> None:
        if name in self.s.safe_states:
            self._fire("safe_point")
            if not self.ctl.working:
                return  # paused here
        handler = self._handlers.get(name)
        if handler is None:
            raise KeyError(f"the task has no handler for its state {name!r}")
        try:
            outcome = handler()
        except DeviceTimeout as e:
            self._emit("timed_out", {"state": name, "error": str(e)})
            outcome = self.task.timed_out(name, e)
        self.check()
        outcome = self._gate(name, outcome)
        self._fire(outcome)

    def _gate(self, state: str, outcome: str) -> str:
        """The outcome to take: ``outcome`` itself, unless the autonomy policy wants an
        operator to confirm it — then wait for ``confirm`` (which may name another outcome)."""
        if not self.s.autonomy.needs_confirmation(state, outcome):
            return outcome
        allowed = (outcome,) if outcome in ("more", FINISHED) else self._outcomes_from(state)
        request = GateRequest(state, outcome, allowed)
        self.ctl.gate.open(request)
        self._emit("gate_waiting", request.as_dict())
        chosen = self.ctl.gate.wait()
        self.check()
        if chosen is None:
            raise Preempted(self.ctl.state_name)
        self._emit("gate_confirmed", {"state": state, "outcome": chosen, "override": chosen != outcome})
        return chosen
