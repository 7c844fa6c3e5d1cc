"""An order of scoop grasps under the cell controller: each line (an object, the plane to
slide on) runs the grasp's states nested in the cell machine's ``running``, on the shared
state runner (``behaviors.engine``) — so pause (at perceive, plan or between grasps), abort,
estop, faults, recovery and operator gates work as for every system.
"""

from __future__ import annotations

import contextlib
import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from scoopcell.behaviors.cell_machine import CellController
from scoopcell.behaviors.engine import CheckedDevice, EventSink, RunnerSettings, StateRunner
from scoopcell.behaviors.scoop_grasp.executor import (
    PlaneName,
    ScoopGrasp,
    ScoopGraspReport,
    ScoopGraspSettings,
)
from scoopcell.behaviors.scoop_grasp.machine import SAFE_STATES, SCOOP_GRASP_ORDER_MACHINE, outcomes_from
from scoopcell.devices.errors import DeviceError, DeviceLost, DeviceTimeout
from scoopcell.devices.interfaces import Arm, DepthCamera, ScoopHand
from scoopcell.planners.grippers.ssg import SoftScoopGripperGeometry

ARM_MOTIONS = frozenset(
    {"move_joints", "move_to_pose", "move_linear", "guarded_move_linear", "force_move_linear"}
)
HAND_MOTIONS = frozenset({"set_dovetails", "flex_fingers", "extend_fingers", "close_scoop", "open_scoop"})


@dataclass(frozen=True)
class GraspLine:
    """One line of a grasp order: the object's name (it names the GA's hull; the camera finds
    the object) and the plane to slide on."""

    object: str
    plane: PlaneName = "table"


@dataclass
class GraspLineResult:
    """How one line went: ``done`` or ``failed`` (None while it runs), where and why it
    failed, the states it went through with their outcomes, and the grasp's own report (the
    plan, the plane, whether the object was in the hand at the drop-off, the time taken)."""

    line: GraspLine
    outcome: str | None = None
    failed_in: str | None = None
    reason: str | None = None
    trace: list[tuple[str, str]] = field(default_factory=list)
    report: ScoopGraspReport = field(default_factory=ScoopGraspReport)

    def as_dict(self) -> dict[str, Any]:
        """As a run log and the state snapshot show it."""
        return {
            "object": self.line.object,
            "plane": self.line.plane,
            "outcome": self.outcome,
            "failed_in": self.failed_in,
            "reason": self.reason,
        }


@dataclass(frozen=True)
class GraspOrderSettings:
    """The grasp's settings (each line's plane replaces theirs), the arm's home (rad), whether a
    fault waits for a supervisor, and a time limit for the whole order (cell clock, s)."""

    grasp: ScoopGraspSettings
    home_q_rad: tuple[float, ...]
    wait_in_fault: bool = True
    time_limit_s: float | None = None
    poll_s: float = 0.02


class ScoopGraspOrder:
    """The executor of a grasp order (a ``TaskExecutor`` of ``behaviors.engine``)."""

    def __init__(
        self,
        arm: Arm,
        hand: ScoopHand,
        camera: DepthCamera,
        geometry: SoftScoopGripperGeometry,
        lines: list[GraspLine],
        controller: CellController,
        settings: GraspOrderSettings,
        on_event: EventSink | None = None,
        clock: Callable[[], float] = time.monotonic,
        on_progress: Callable[[list[GraspLineResult]], None] | None = None,
        held: Callable[[], bool] | None = None,
    ) -> None:
        """``held``: whether the object is in the hand at the drop-off (the SSG has no in-hand
        sensor: the simulation's judge, or an operator, may answer)."""
        self.ctl = controller
        self._held = held
        self.s = settings
        self._emit = on_event or (lambda name, data: None)
        self._clock = clock
        self._on_progress = on_progress or (lambda results: None)
        self._runner = StateRunner(
            controller,
            self,
            RunnerSettings(
                safe_states=frozenset(SAFE_STATES),
                wait_in_fault=settings.wait_in_fault,
                time_limit_s=settings.time_limit_s,
                poll_s=settings.poll_s,
            ),
            outcomes_from,
            self._emit,
            clock,
        )
        self.arm: Arm = CheckedDevice(arm, ARM_MOTIONS, self._runner.check)
        self.hand: ScoopHand = CheckedDevice(hand, HAND_MOTIONS, self._runner.check)
        self.camera = camera
        self.g = geometry
        self.results = [GraspLineResult(line) for line in lines]
        self._index = 0
        self._t_line = clock()
        self._grasp = self._new_grasp()

    def run(self) -> list[GraspLineResult]:
        """Work the order until the cell rests; each line's result."""
        self._runner.run()
        return self.results

    def _new_grasp(self) -> ScoopGrasp:
        line = self.results[min(self._index, len(self.results) - 1)].line
        return ScoopGrasp(
            self.arm,
            self.hand,
            self.camera,
            self.g,
            dataclasses.replace(self.s.grasp, plane=line.plane),
            on_event=self._emit,
            held=self._held,
            clock=self._clock,
            object_name=line.object,
        )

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
        self._emit("scoop_grasp_state", {"line": self._index, "state": state, "outcome": outcome, "why": why})
        if outcome != "succeeded" and state != "retreat" and result.failed_in is None:
            result.failed_in, result.reason = state, why
        if state == "release" and outcome == "succeeded":
            result.outcome = "done"
        return outcome

    def _next(self) -> str:
        result = self.results[self._index]
        if result.outcome is None:
            result.outcome = "failed"
        result.report = self._grasp.report
        rep = result.report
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
        set by each grasp's ``set_fingers``)."""
        home = np.asarray(self.s.home_q_rad)
        if float(np.max(np.abs(self.arm.joint_state().q_rad - home))) > 1e-3:
            self.arm.move_joints(home)
        self._t_line = self._clock()

    def recover(self) -> None:
        """After a fault or an estop: stop what is left, open the hand, lift clear (8 cm, where
        there is room) and home; the line that was interrupted is grasped again from the start."""
        with contextlib.suppress(DeviceError):
            self.arm.stop()
        self.hand.open_scoop()
        self.hand.extend_fingers()
        up = self.arm.tcp_pose()
        up[2, 3] += 0.08
        with contextlib.suppress(DeviceError):
            self.arm.move_linear(up, 0.1)
        self.arm.move_joints(np.asarray(self.s.home_q_rad))
        if self._index < len(self.results):
            self.results[self._index] = GraspLineResult(self.results[self._index].line)
            self._grasp = self._new_grasp()
        self._emit("recovered", {"line": self._index})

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


def run_single_grasp(
    arm: Arm,
    hand: ScoopHand,
    camera: DepthCamera,
    geometry: SoftScoopGripperGeometry,
    settings: ScoopGraspSettings,
    home_q_rad: tuple[float, ...],
    object_name: str = "object",
    on_event: EventSink | None = None,
    held: Callable[[], bool] | None = None,
    clock: Callable[[], float] = time.monotonic,
) -> ScoopGraspReport:
    """One scoop grasp (``settings.plane``) as an order of one line under a cell controller of
    its own, without a supervisor (a fault aborts): ``scoopcell grasp`` and the campaigns of
    Experiments 1 and 2. The report says ``done`` or ``failed``, where and why."""
    ctl = CellController(stop_arm=arm.stop, task_machine=SCOOP_GRASP_ORDER_MACHINE)
    order = ScoopGraspOrder(
        arm,
        hand,
        camera,
        geometry,
        [GraspLine(object_name, settings.plane)],
        ctl,
        GraspOrderSettings(settings, home_q_rad, wait_in_fault=False),
        on_event=on_event,
        clock=clock,
        held=held,
    )
    result = order.run()[0]
    if result.outcome is None:  # aborted before the line ended (a device lost)
        result.report.outcome = "failed"
        result.report.failed_in = result.failed_in or ctl.last_task_state
        result.report.reason = result.reason or f"the cell ended {ctl.state_name}"
        result.report.trace = result.trace
    return result.report
