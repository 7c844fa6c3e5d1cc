"""The primitives system's cell service (``scoopcell serve`` of a ``kind: primitives`` task
file): an order on ``start`` (``{"order": [{"object", "primitive"?}]}``), each line grasped
with the learned primitives and carried to the drop-off by ``PrimitivesOrder`` on the shared
state runner. It composes two systems (the bench's zenoh clients are the scoop-grasp
system's), so it lives with the services."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import zenoh

from scoopcell.app.config.loading import ConfigError, read_yaml, validate
from scoopcell.app.config.primitives_grasp import grasp_settings
from scoopcell.app.primitives.task import PrimitivesOrderConfig, PrimitivesTask
from scoopcell.app.scoop_grasp.bench_file import SsgCellFile, load_ssg_cell
from scoopcell.app.services.cell_service import Printer
from scoopcell.app.services.ssg_order_service import SsgOrderService, log_event
from scoopcell.behaviors.grasp_order import OrderSettings
from scoopcell.behaviors.primitives.machine import PRIMITIVES_ORDER_MACHINE
from scoopcell.behaviors.primitives.order import PrimitiveLine, PrimitivesOrder
from scoopcell.planners.primitives.library import PrimitivesChooser


@dataclass(frozen=True)
class ResolvedPrimitivesTask:
    """A primitives task with its bench file loaded and its chooser built."""

    path: Path
    task: PrimitivesTask
    cell: SsgCellFile
    cell_path: Path
    chooser: PrimitivesChooser


def load_primitives_task(path: Path) -> ResolvedPrimitivesTask:
    """Load and check the task, its bench and its models (ConfigError naming file and field)."""
    from scoopcell.app.primitives.fit import load_models

    task = validate(PrimitivesTask, read_yaml(path), path)
    cell_path = (path.parent / task.cell).resolve()
    try:
        models = load_models(Path(task.models))[task.approach]
        classify = None
        if task.approach == "shape":
            from scoopcell.app.primitives.shape_cnn import ShapeClassifier

            classify = ShapeClassifier(Path(task.models))
    except FileNotFoundError as e:
        raise ConfigError(f"{path}: field models: {e}") from None
    return ResolvedPrimitivesTask(
        path, task, load_ssg_cell(cell_path), cell_path, PrimitivesChooser(models, classify)
    )


class PrimitivesService(SsgOrderService):
    """The SSG bench on zenoh, grasping with learned primitives (see ``app.services.cell_service``)."""

    def __init__(
        self,
        resolved: ResolvedPrimitivesTask,
        session: zenoh.Session,
        runs_dir: Path,
        say: Printer | None = None,
    ) -> None:
        self.resolved = resolved
        z = resolved.cell.zenoh
        super().__init__(
            resolved.cell.cell_id, z.call_timeout_s, session, runs_dir, PRIMITIVES_ORDER_MACHINE, say
        )

    def _start_order(self, body: dict[str, Any]) -> dict[str, Any]:
        order = self._order_from(PrimitivesOrderConfig, body, '{"order": [{"object", "primitive"?}, ...]}')
        lines = [PrimitiveLine(line.object, line.primitive) for line in order.order]
        task, cell = self.resolved.task, self.resolved.cell
        log = self._open_run(self.resolved, "primitives", [line.model_dump() for line in order.order])
        grasp = grasp_settings(cell, task.seed)
        self._begin(lines)
        executor = PrimitivesOrder(
            self.bench.arm,
            self.bench.hand,
            self.bench.camera,
            self.resolved.chooser,
            lines,
            self.controller,
            grasp,
            OrderSettings(tuple(cell.arm.home_q_rad), wait_in_fault=True, time_limit_s=task.time_limit_s),
            on_event=lambda name, data: log_event(log, name, data),
            on_progress=self._progress,
        )
        self._launch(log, time.monotonic, executor.run, lambda results: self._finish(log, results))
        return {"run_id": log.run_id}
