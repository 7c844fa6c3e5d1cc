"""An order of scoop grasps under the cell controller: each line (an object, the plane to
slide on) runs the scoop grasp's states nested in the cell machine's ``running``, on the shared
order of SSG grasps (``behaviors.grasp_order``) — so pause (at perceive, plan or between
grasps), abort, estop, faults, recovery and operator gates work as for every system.
"""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from scoopcell.behaviors.cell_machine import CellController
from scoopcell.behaviors.engine import EventSink
from scoopcell.behaviors.grasp_order import GraspLineResult, OrderSettings, SsgGraspOrder, run_single
from scoopcell.behaviors.scoop_grasp.executor import (
    PlaneName,
    ScoopGrasp,
    ScoopGraspReport,
    ScoopGraspSettings,
)
from scoopcell.behaviors.scoop_grasp.machine import (
    SAFE_STATES,
    SCOOP_GRASP_MACHINE,
    SCOOP_GRASP_ORDER_MACHINE,
)
from scoopcell.devices.interfaces import Arm, DepthCamera, ScoopHand
from scoopcell.planners.grippers.ssg import SoftScoopGripperGeometry

__all__ = ["GraspLine", "GraspLineResult", "GraspOrderSettings", "ScoopGraspOrder", "run_single_grasp"]


@dataclass(frozen=True)
class GraspLine:
    """One line of a grasp order: the object's name (it names the GA's hull; the camera finds
    the object) and the plane to slide on."""

    object: str
    plane: PlaneName = "table"

    def as_dict(self) -> dict[str, Any]:
        """As the run log shows the line."""
        return {"object": self.object, "plane": self.plane}


@dataclass(frozen=True)
class GraspOrderSettings:
    """The grasp's settings (each line's plane replaces theirs), the arm's home (rad), whether a
    fault waits for a supervisor, and a time limit for the whole order (cell clock, s)."""

    grasp: ScoopGraspSettings
    home_q_rad: tuple[float, ...]
    wait_in_fault: bool = True
    time_limit_s: float | None = None
    poll_s: float = 0.02


class ScoopGraspOrder(SsgGraspOrder):
    """The executor of a scoop-grasp order: the shared SSG order with the scoop grasp's machine
    and a ``ScoopGrasp`` per line."""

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
        emit = on_event or (lambda name, data: None)

        def new_grasp(line: GraspLine, checked_arm: Arm, checked_hand: ScoopHand) -> ScoopGrasp:
            return ScoopGrasp(
                checked_arm,
                checked_hand,
                camera,
                geometry,
                dataclasses.replace(settings.grasp, plane=line.plane),
                on_event=emit,
                held=held,
                clock=clock,
                object_name=line.object,
            )

        super().__init__(
            arm,
            hand,
            list(lines),
            controller,
            OrderSettings(
                settings.home_q_rad, settings.wait_in_fault, settings.time_limit_s, settings.poll_s
            ),
            SCOOP_GRASP_MACHINE,
            SAFE_STATES,
            new_grasp,
            on_event=emit,
            clock=clock,
            on_progress=on_progress,
            state_event="scoop_grasp_state",
        )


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
    report: ScoopGraspReport = run_single(order, ctl)
    return report
