"""The SoftHand's top grasps as an order under the cell controller (the shared order of
``behaviors.grasp_order``, with the SoftHand's one motor in place of the SSG's)."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

from scoopcell.behaviors.cell_machine import CellController
from scoopcell.behaviors.engine import EventSink
from scoopcell.behaviors.grasp_order import OrderSettings, SsgGraspOrder, order_machine, run_single
from scoopcell.behaviors.scoop_design.machine import SAFE_STATES, TOP_GRASP_MACHINE
from scoopcell.behaviors.scoop_design.top_grasp import SoftHandTopGrasp, TopGraspReport, TopGraspSettings
from scoopcell.devices.interfaces import Arm, DepthCamera, SynergyHand
from scoopcell.planners.hand_closure import TopGraspHand


@dataclass(frozen=True)
class TopGraspLine:
    """One line: the object (a name for the log: the camera finds it)."""

    object: str

    def as_dict(self) -> dict[str, Any]:
        """As the run log shows the line."""
        return {"object": self.object}


class SoftHandOrder(SsgGraspOrder):
    """The executor of an order of SoftHand top grasps."""

    hand_motions = frozenset({"close", "open"})

    def open_hand(self) -> None:
        """Release the tendon."""
        self.hand.open()


def run_top_grasp(
    arm: Arm,
    hand: SynergyHand,
    camera: DepthCamera,
    geometry: TopGraspHand,
    settings: TopGraspSettings,
    home_q_rad: tuple[float, ...],
    object_name: str = "object",
    on_event: EventSink | None = None,
    held: Callable[[], bool] | None = None,
    clock: Callable[[], float] = time.monotonic,
) -> TopGraspReport:
    """One top grasp as an order of one line under a cell controller of its own, without a
    supervisor (a fault aborts): the trials."""
    ctl = CellController(stop_arm=arm.stop, task_machine=order_machine(TOP_GRASP_MACHINE))
    emit = on_event or (lambda name, data: None)

    def new_grasp(line: TopGraspLine, checked_arm: Arm, checked_hand: SynergyHand) -> SoftHandTopGrasp:
        return SoftHandTopGrasp(checked_arm, checked_hand, camera, geometry, settings, emit, held, clock)

    order = SoftHandOrder(
        arm,
        hand,
        [TopGraspLine(object_name)],
        ctl,
        OrderSettings(home_q_rad, wait_in_fault=False),
        TOP_GRASP_MACHINE,
        SAFE_STATES,
        new_grasp,
        on_event=emit,
        clock=clock,
        state_event="top_grasp_state",
    )
    report: TopGraspReport = run_single(order, ctl)
    return report
