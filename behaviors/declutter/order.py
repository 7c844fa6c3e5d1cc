"""Decluttering under the cell controller: an order of up to ``max_actions`` actions of the
learned policy with the Soft ScoopGripper, each a machine (``behaviors.declutter.machine``)
nested in the cell machine's ``running`` on the shared SSG order (``behaviors.grasp_order``),
so pause (between actions), abort, estop, faults and recovery work as for every system. The
order ends when the table is clear, after ``max_failures_in_row`` actions in a row that took
nothing (a grasp the hand did not hold), or after the last action."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Protocol

from scoopcell.behaviors.cell_machine import CellController
from scoopcell.behaviors.declutter.machine import DECLUTTER_ACTION_MACHINE, SAFE_STATES
from scoopcell.behaviors.declutter.primitives import ActionOutcome
from scoopcell.behaviors.declutter.ssg_primitives import SsgDeclutterPrimitives, SsgDeclutterSettings
from scoopcell.behaviors.engine import EventSink
from scoopcell.behaviors.grasp_order import OrderSettings, SsgGraspOrder
from scoopcell.devices.interfaces import Arm, DepthCamera, ScoopHand
from scoopcell.planners.declutter.actions import PixelAction
from scoopcell.planners.declutter.heightmap import Heightmap, WorkspaceSpec, heightmap_from_rgbd
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec


class ActionChooser(Protocol):
    """The policy: an action for a heightmap."""

    def action_for(self, hm: Heightmap) -> PixelAction: ...

    def note_futile(self, action: PixelAction, hm: Heightmap) -> None:
        """``action``, chosen on ``hm``, did nothing: the arm refused it, or it took nothing and
        changed nothing (not to be chosen again on that scene)."""


@dataclass(frozen=True)
class DeclutterLine:
    """One action of the order (its place in it)."""

    index: int

    @property
    def object(self) -> str:
        """What the run log shows as the line's object."""
        return f"action {self.index + 1}"

    def as_dict(self) -> dict[str, Any]:
        """As the run log shows the line."""
        return {"action": self.index + 1}


@dataclass
class ActionReport:
    """How one action went: the shared fields of a grasp report, the action, the hand's
    verdict, whether the table was clear."""

    outcome: str = "failed"
    failed_in: str | None = None
    reason: str | None = None
    trace: list[tuple[str, str]] = field(default_factory=list)
    duration_s: float = 0.0
    action: PixelAction | None = None
    held: bool = False
    cleared: bool = False


@dataclass
class DeclutterContext:
    """What the actions of one order share: the camera, the policy, the workspace, the SSG's
    spec and settings, the hand's calibration, the count of actions in a row that took nothing."""

    camera: DepthCamera
    chooser: ActionChooser
    workspace: WorkspaceSpec
    spec: SoftScoopGripperSpec
    settings: SsgDeclutterSettings
    max_failures_in_row: int
    empty_flex_rad: float | None = None
    failures_in_row: int = 0
    cleared: bool = False


class DeclutterAction:
    """The states of one action as handlers (see ``behaviors.declutter.machine``)."""

    def __init__(self, ctx: DeclutterContext, arm: Arm, hand: ScoopHand) -> None:
        self.ctx, self.arm, self.hand = ctx, arm, hand
        self.prims = SsgDeclutterPrimitives(
            arm, hand, ctx.spec, ctx.settings, empty_flex_rad=ctx.empty_flex_rad
        )
        self.report = ActionReport()
        self._hm: Heightmap | None = None
        self._outcome: ActionOutcome | None = None

    def handlers(self) -> dict[str, Callable[[], tuple[str, str | None]]]:
        """Each state's handler."""
        return {
            "perceive": self._perceive,
            "decide": self._decide,
            "act": self._act,
            "release": self._release,
            "home": self._home,
            "retreat": self._retreat,
        }

    def _perceive(self) -> tuple[str, str | None]:
        f = self.ctx.camera.read_rgbd()
        self._hm = heightmap_from_rgbd(
            f.image_bgr[:, :, ::-1], f.depth_m, f.intrinsics.matrix(), f.T_world_camera, self.ctx.workspace
        )
        if self._hm.looks_clear():
            self.ctx.cleared = self.report.cleared = True
            return "cleared", "the table is clear"
        return "succeeded", None

    def _decide(self) -> tuple[str, str | None]:
        assert self._hm is not None
        self.report.action = self.ctx.chooser.action_for(self._hm)
        return "succeeded", None

    def _act(self) -> tuple[str, str | None]:
        assert self._hm is not None and self.report.action is not None
        a = self.report.action
        self._outcome = (
            self.prims.grasp(a, self._hm) if a.primitive == "grasp" else self.prims.push(a, self._hm)
        )
        self.ctx.empty_flex_rad = self.prims.empty_flex_rad
        if not self._outcome.executed:
            self.ctx.chooser.note_futile(a, self._hm)
            return "failed", self._outcome.reason
        return "succeeded", None

    def _release(self) -> tuple[str, str | None]:
        held = bool(self._outcome is not None and self._outcome.motor_success)
        self.prims.release(over_bin=held)
        self.report.held = held
        took = held or (self._outcome is not None and self._outcome.primitive == "push")
        if not held and self._hm is not None and self.report.action is not None:
            self.ctx.chooser.note_futile(self.report.action, self._hm)  # if the scene stays as it was
        self.ctx.failures_in_row = 0 if took else self.ctx.failures_in_row + 1
        return "succeeded", None

    def _home(self) -> tuple[str, str | None]:
        self.prims.home()
        return "succeeded", None

    def _retreat(self) -> tuple[str, str | None]:
        self.ctx.failures_in_row += 1
        self.prims.release(over_bin=False)
        self.prims.home()
        return "succeeded", None


class DeclutterOrder(SsgGraspOrder):
    """The executor of a decluttering order (a ``TaskExecutor`` of ``behaviors.engine``)."""

    def __init__(
        self,
        arm: Arm,
        hand: ScoopHand,
        ctx: DeclutterContext,
        max_actions: int,
        controller: CellController,
        order: OrderSettings,
        on_event: EventSink | None = None,
        clock: Callable[[], float] = time.monotonic,
        on_progress: Callable[[list[Any]], None] | None = None,
    ) -> None:
        self.ctx = ctx
        super().__init__(
            arm,
            hand,
            [DeclutterLine(k) for k in range(max_actions)],
            controller,
            order,
            DECLUTTER_ACTION_MACHINE,
            SAFE_STATES,
            lambda line, checked_arm, checked_hand: DeclutterAction(ctx, checked_arm, checked_hand),
            on_event=on_event,
            clock=clock,
            on_progress=on_progress,
            state_event="declutter_state",
        )

    def _grasp_state(self, state: str) -> str:
        outcome = super()._grasp_state(state)
        result = self.results[self._index]
        if outcome == "cleared":
            result.outcome, result.failed_in = "done", None  # nothing to do: the reason says so
        elif state == "home" and outcome == "succeeded":
            result.outcome = "done"
        return outcome

    def _next(self) -> str:
        out = super()._next()
        if out == "more" and (self.ctx.cleared or self.ctx.failures_in_row >= self.ctx.max_failures_in_row):
            del self.results[self._index :]
            self._on_progress(self.results)
            return "finished"
        return out
