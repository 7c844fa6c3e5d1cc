"""The scoop-grasp system's cell service (``scoopcell serve`` of a ``kind: scoop_grasp`` task
file): a grasp order on ``start`` (``{"order": [{"object", "plane"?}]}``), each line scooped
and carried to the drop-off by ``ScoopGraspOrder`` on the shared state runner."""

from __future__ import annotations

import time
from pathlib import Path
from typing import Any

import zenoh
from pydantic import ValidationError

from scoopcell.app.runs.run_log import RunLog
from scoopcell.app.scoop_grasp.run import bench_grasp_settings
from scoopcell.app.scoop_grasp.sim_service import SsgBenchClients
from scoopcell.app.scoop_grasp.task import GraspOrder, ResolvedGraspTask
from scoopcell.app.services.cell_service import CellServiceBase, Printer, Refused
from scoopcell.behaviors.scoop_grasp.machine import SCOOP_GRASP_ORDER_MACHINE
from scoopcell.behaviors.scoop_grasp.order import (
    GraspLine,
    GraspLineResult,
    GraspOrderSettings,
    ScoopGraspOrder,
)
from scoopcell.devices.zenoh_client import ArmClient, DepthCameraClient, ForceTorqueClient, ScoopHandClient

DEVICE_NAMES = ("arm", "hand", "camera", "ft")


class ScoopGraspService(CellServiceBase):
    """The SSG bench on zenoh (see ``app.services.cell_service``)."""

    start_fields = frozenset({"order"})

    def __init__(
        self, resolved: ResolvedGraspTask, session: zenoh.Session, runs_dir: Path, say: Printer | None = None
    ) -> None:
        self.resolved = resolved
        self._results: list[GraspLineResult] = []
        cid, timeout_s = resolved.cell.cell_id, resolved.cell.zenoh.call_timeout_s
        self.bench = SsgBenchClients(
            arm=ArmClient(session, cid, "arm", timeout_s),
            hand=ScoopHandClient(session, cid, "hand", timeout_s),
            camera=DepthCameraClient(session, cid, "camera", timeout_s),
            ft=ForceTorqueClient(session, cid, "ft", timeout_s),
        )
        super().__init__(
            cid, session, runs_dir, self.bench, DEVICE_NAMES, SCOOP_GRASP_ORDER_MACHINE, "autonomous", say
        )

    def _order_view(self) -> list[dict[str, Any]]:
        return [r.as_dict() for r in self._results]

    def _start_order(self, body: dict[str, Any]) -> dict[str, Any]:
        if "order" not in body:
            raise Refused('start needs an order: {"order": [{"object", "plane"?}, ...]}')
        try:
            order = GraspOrder.model_validate(body)
        except ValidationError as e:
            first = e.errors()[0]
            where = ".".join(str(p) for p in first["loc"]) or "payload"
            raise Refused(f"bad order: {where}: {first['msg']}") from None
        lines = [GraspLine(line.object, line.plane) for line in order.order]
        task, cell = self.resolved.task, self.resolved.cell
        log = self._attach(RunLog(self.runs_dir))
        log.write_config(
            {
                "kind": "scoop_grasp",
                "task_file": str(self.resolved.path),
                "task": task.model_dump(mode="json"),
                "cell_file": str(self.resolved.cell_path),
                "order": [line.model_dump() for line in order.order],
            }
        )
        log.event("run_started", system="scoop_grasp", order=[r.model_dump() for r in order.order])
        settings = GraspOrderSettings(
            bench_grasp_settings(cell, seed=task.seed, objective=task.objective),
            tuple(cell.arm.home_q_rad),
            wait_in_fault=True,
            time_limit_s=task.time_limit_s,
        )
        with self._lock:
            self._results = [GraspLineResult(line) for line in lines]

        def on_progress(results: list[GraspLineResult]) -> None:
            with self._lock:
                self._results = list(results)

        executor = ScoopGraspOrder(
            self.bench.arm,
            self.bench.hand,
            self.bench.camera,
            cell.gripper.geometry(),
            lines,
            self.controller,
            settings,
            on_event=lambda name, data: _log_event(log, name, data),
            on_progress=on_progress,
        )
        self._launch(log, time.monotonic, executor.run, lambda results: self._finish(log, results))
        return {"run_id": log.run_id}

    def _finish(self, log: RunLog, results: list[GraspLineResult]) -> dict[str, Any]:
        with self._lock:
            self._results = list(results)
        lines = [r.as_dict() for r in results]
        done = sum(r.outcome == "done" for r in results)
        final = self.controller.state_name
        success = final == "done" and done == len(results)
        log.event("run_finished", success=success, done=done, lines=lines)
        log.write_summary({"run_id": log.run_id, "success": success, "final_state": final, "lines": lines})
        not_done = [f"{r.line.object}: {r.failed_in}: {r.reason}" for r in results if r.outcome != "done"]
        return {"run_id": log.run_id, "success": success, "final_state": final, "not_done": not_done}


def _log_event(log: RunLog, name: str, data: dict[str, Any]) -> None:
    log.event(name, **data)
