"""An order of primitive grasps under the cell controller (the shared SSG order,
``behaviors.grasp_order``): each line names an object and, optionally, which of its class's
primitives to use."""

from __future__ import annotations

import dataclasses
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from scoopcell.behaviors.cell_machine import CellController
from scoopcell.behaviors.engine import EventSink
from scoopcell.behaviors.grasp_order import GraspLineResult, OrderSettings, SsgGraspOrder, run_single
from scoopcell.behaviors.primitives.executor import (
    PrimitiveGrasp,
    PrimitiveGraspReport,
    PrimitiveGraspSettings,
)
from scoopcell.behaviors.primitives.machine import (
    PRIMITIVE_GRASP_MACHINE,
    PRIMITIVES_ORDER_MACHINE,
    SAFE_STATES,
)
from scoopcell.devices.interfaces import Arm, DepthCamera, ScoopHand
from scoopcell.planners.primitives.choice import GraspChooser


@dataclass(frozen=True)
class PrimitiveLine:
    """One line: the object (a name for the log: the camera finds it) and the primitive index
    of its class to use (None: the chooser's pick)."""

    object: str
    primitive_index: int | None = None

    def as_dict(self) -> dict[str, Any]:
        """As the run log shows the line."""
        return {"object": self.object, "primitive_index": self.primitive_index}


class PrimitivesOrder(SsgGraspOrder):
    """The executor of an order of primitive grasps."""

    def __init__(
        self,
        arm: Arm,
        hand: ScoopHand,
        camera: DepthCamera,
        chooser: GraspChooser,
        lines: list[PrimitiveLine],
        controller: CellController,
        grasp: PrimitiveGraspSettings,
        order: OrderSettings,
        on_event: EventSink | None = None,
        clock: Callable[[], float] = time.monotonic,
        on_progress: Callable[[list[GraspLineResult]], None] | None = None,
        held: Callable[[], bool] | None = None,
    ) -> None:
        """``held``: the judge of the object in the hand at the drop-off, where there is one."""
        emit = on_event or (lambda name, data: None)

        def new_grasp(line: PrimitiveLine, checked_arm: Arm, checked_hand: ScoopHand) -> PrimitiveGrasp:
            settings = dataclasses.replace(grasp, primitive_index=line.primitive_index)
            return PrimitiveGrasp(checked_arm, checked_hand, camera, chooser, settings, emit, held, clock)

        super().__init__(
            arm,
            hand,
            list(lines),
            controller,
            order,
            PRIMITIVE_GRASP_MACHINE,
            SAFE_STATES,
            new_grasp,
            on_event=emit,
            clock=clock,
            on_progress=on_progress,
            state_event="primitive_grasp_state",
        )


def run_primitive_grasp(
    arm: Arm,
    hand: ScoopHand,
    camera: DepthCamera,
    chooser: GraspChooser,
    settings: PrimitiveGraspSettings,
    home_q_rad: tuple[float, ...],
    object_name: str = "object",
    on_event: EventSink | None = None,
    held: Callable[[], bool] | None = None,
    clock: Callable[[], float] = time.monotonic,
) -> PrimitiveGraspReport:
    """One grasp as an order of one line under a cell controller of its own, without a
    supervisor (a fault aborts): demonstrations and trials."""
    ctl = CellController(stop_arm=arm.stop, task_machine=PRIMITIVES_ORDER_MACHINE)
    order = PrimitivesOrder(
        arm,
        hand,
        camera,
        chooser,
        [PrimitiveLine(object_name, settings.primitive_index)],
        ctl,
        settings,
        OrderSettings(home_q_rad, wait_in_fault=False),
        on_event=on_event,
        clock=clock,
        held=held,
    )
    report: PrimitiveGraspReport = run_single(order, ctl)
    return report
