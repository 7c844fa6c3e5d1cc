"""What the cell services of the SSG bench's systems share (the scoop grasp of ch. 3, the
primitives of ch. 4): the bench's four device clients, an order's payload checked against
its model, the view of the lines, and the run's summary when the order ends."""

from __future__ import annotations

from pathlib import Path
from typing import Any, Protocol, TypeVar

import zenoh
from pydantic import BaseModel, ValidationError

from scoopcell.app.runs.run_log import RunLog
from scoopcell.app.scoop_grasp.sim_service import SsgBenchClients
from scoopcell.app.services.cell_service import CellServiceBase, Printer, Refused
from scoopcell.behaviors.grasp_order import GraspLineResult
from scoopcell.devices.zenoh_client import ArmClient, DepthCameraClient, ForceTorqueClient, ScoopHandClient

DEVICE_NAMES = ("arm", "hand", "camera", "ft")
Order = TypeVar("Order", bound=BaseModel)


class ResolvedSsgTask(Protocol):
    """What a run's config names of a served task: its file, the task, its cell file."""

    @property
    def path(self) -> Path: ...

    @property
    def task(self) -> BaseModel: ...

    @property
    def cell_path(self) -> Path: ...


class SsgOrderService(CellServiceBase):
    """A cell service of the SSG bench on zenoh taking orders of grasps (see
    ``app.services.cell_service``); a system gives its machine and ``_start_order``."""

    start_fields = frozenset({"order"})

    def __init__(
        self,
        cell_id: str,
        call_timeout_s: float,
        session: zenoh.Session,
        runs_dir: Path,
        machine: dict[str, Any],
        say: Printer | None = None,
    ) -> None:
        self._results: list[GraspLineResult] = []
        self.bench = SsgBenchClients(
            arm=ArmClient(session, cell_id, "arm", call_timeout_s),
            hand=ScoopHandClient(session, cell_id, "hand", call_timeout_s),
            camera=DepthCameraClient(session, cell_id, "camera", call_timeout_s),
            ft=ForceTorqueClient(session, cell_id, "ft", call_timeout_s),
        )
        super().__init__(cell_id, session, runs_dir, self.bench, DEVICE_NAMES, machine, "autonomous", say)

    def _order_view(self) -> list[dict[str, Any]]:
        return [r.as_dict() for r in self._results]

    @staticmethod
    def _order_from(model: type[Order], body: dict[str, Any], shape: str) -> Order:
        """``body`` as the order ``model`` (Refused naming the first bad field; ``shape`` shows
        what an order looks like)."""
        if "order" not in body:
            raise Refused(f"start needs an order: {shape}")
        try:
            return model.model_validate(body)
        except ValidationError as e:
            first = e.errors()[0]
            where = ".".join(str(p) for p in first["loc"]) or "payload"
            raise Refused(f"bad order: {where}: {first['msg']}") from None

    def _open_run(self, resolved: ResolvedSsgTask, system: str, order: Any, **extra: Any) -> RunLog:
        """A new run's log, attached to the service, with its config (the system, the task
        file and task, the cell file, ``extra``, the order) and its ``run_started`` event."""
        log = self._attach(RunLog(self.runs_dir))
        log.write_config(
            {
                "kind": system,
                "task_file": str(resolved.path),
                "task": resolved.task.model_dump(mode="json"),
                "cell_file": str(resolved.cell_path),
                **extra,
                "order": order,
            }
        )
        log.event("run_started", system=system, order=order)
        return log

    def _begin(self, lines: list[Any]) -> None:
        with self._lock:
            self._results = [GraspLineResult(line) for line in lines]

    def _progress(self, results: list[GraspLineResult]) -> None:
        with self._lock:
            self._results = list(results)

    def _finish(self, log: RunLog, results: list[GraspLineResult]) -> dict[str, Any]:
        self._progress(results)
        lines = [r.as_dict() for r in results]
        done = sum(r.outcome == "done" for r in results)
        final = self.controller.state_name
        success = final == "done" and done == len(results)
        log.event("run_finished", success=success, done=done, lines=lines)
        log.write_summary({"run_id": log.run_id, "success": success, "final_state": final, "lines": lines})
        not_done = [f"{r.line.object}: {r.failed_in}: {r.reason}" for r in results if r.outcome != "done"]
        return {"run_id": log.run_id, "success": success, "final_state": final, "not_done": not_done}


def log_event(log: RunLog, name: str, data: dict[str, Any]) -> None:
    """An executor's event into the run log."""
    log.event(name, **data)
