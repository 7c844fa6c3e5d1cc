"""The scoop-grasp system's cell service (``scoopcell serve`` of a ``kind: scoop_grasp`` task
file): a grasp order on ``start`` (``{"order": [{"object", "plane"?}]}``), each line scooped
and carried to the drop-off by ``ScoopGraspOrder`` on the shared state runner."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import zenoh

from scoopcell.app.scoop_grasp.run import bench_grasp_settings
from scoopcell.app.scoop_grasp.task import GraspOrder, ResolvedGraspTask
from scoopcell.app.services.cell_service import Printer
from scoopcell.app.services.ssg_order_service import SsgOrderService, log_event
from scoopcell.behaviors.scoop_grasp.machine import SCOOP_GRASP_ORDER_MACHINE
from scoopcell.behaviors.scoop_grasp.order import GraspLine, GraspOrderSettings, ScoopGraspOrder


class ScoopGraspService(SsgOrderService):
    """The SSG bench on zenoh (see ``app.services.cell_service``)."""

    def __init__(
        self, resolved: ResolvedGraspTask, session: zenoh.Session, runs_dir: Path, say: Printer | None = None
    ) -> None:
        self.resolved = resolved
        z = resolved.cell.zenoh
        super().__init__(
            resolved.cell.cell_id, z.call_timeout_s, session, runs_dir, SCOOP_GRASP_ORDER_MACHINE, say
        )

    def _start_order(self, body: dict[str, Any]) -> dict[str, Any]:
        order = self._order_from(GraspOrder, body, '{"order": [{"object", "plane"?}, ...]}')
        lines = [GraspLine(line.object, line.plane) for line in order.order]
        task, cell = self.resolved.task, self.resolved.cell
        log = self._open_run(self.resolved, "scoop_grasp", [line.model_dump() for line in order.order])
        settings = GraspOrderSettings(
            bench_grasp_settings(cell, seed=task.seed, objective=task.objective),
            tuple(cell.arm.home_q_rad),
            wait_in_fault=True,
            time_limit_s=task.time_limit_s,
        )
        self._begin(lines)
        executor = ScoopGraspOrder(
            self.bench.arm,
            self.bench.hand,
            self.bench.camera,
            cell.gripper.geometry(),
            lines,
            self.controller,
            settings,
            on_event=lambda name, data: log_event(log, name, data),
            on_progress=self._progress,
        )
        self._launch(log, time.monotonic, executor.run, lambda results: self._finish(log, results))
        return {"run_id": log.run_id}
