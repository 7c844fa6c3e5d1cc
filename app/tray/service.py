"""The tray system's cell service (``scoopcell serve`` of a ``kind: tray`` task file): a tray
order on ``start`` (or ``{"resume": RUN_DIR}``), worked by the tray executor; what the
sources hold is remembered from order to order."""

from __future__ import annotations

import time
from dataclasses import asdict
from pathlib import Path
from typing import Any

import zenoh
from pydantic import ValidationError

from scoopcell.app.config.loading import ConfigError
from scoopcell.app.runs.run_log import RunLog
from scoopcell.app.services.cell_service import CellServiceBase, Printer, Refused
from scoopcell.app.tray.resume import NothingToResume, ResumePoint, read_resume_point
from scoopcell.app.tray.run import (
    begin_run,
    execute_order,
    note_items_at_start,
    order_lines,
    read_items_at_start,
    remote_items_report,
    summarise_run,
    time_summary,
)
from scoopcell.app.tray.sim_service import DEVICE_NAMES, CellClients
from scoopcell.app.tray.stock import load_stock, save_stock, stock_path
from scoopcell.app.tray.task import OrderLineConfig, ResolvedTask, SourceFill, TrayTask, check_order
from scoopcell.behaviors.tray.executor import LineProgress, OrderLine, TrayReport, TraySettings
from scoopcell.behaviors.tray.machine import TRAY_MACHINE
from scoopcell.devices.zenoh_client import ArmClient, CameraClient, ForceTorqueClient, GripperClient


class TrayCellService(CellServiceBase):
    """The tray cell on zenoh (see ``app.services.cell_service``)."""

    start_fields = frozenset({"order", "sources", "resume"})

    def __init__(
        self,
        resolved: ResolvedTask,
        session: zenoh.Session,
        runs_dir: Path,
        say: Printer | None = None,
        connect: list[str] | None = None,
    ) -> None:
        """``connect``: the endpoints the devices were reached at (written into each run's
        config, so a later ``--resume`` finds them)."""
        self.resolved = resolved
        self._connect = list(connect or [])
        self._progress: list[LineProgress] = []
        # What the sources hold, as far as this service knows: its last scans, kept on disk.
        self._stock_file = stock_path(runs_dir, resolved.cell.cell_id)
        self._sources, said = load_stock(self._stock_file, resolved.task.sources)
        cid, timeout_s = resolved.cell.cell_id, resolved.cell.zenoh.call_timeout_s
        devices = CellClients(
            arm=ArmClient(session, cid, "arm", timeout_s),
            gripper=GripperClient(session, cid, "gripper", timeout_s),
            camera=CameraClient(session, cid, "camera", timeout_s),
            ft=ForceTorqueClient(session, cid, "ft", timeout_s),
        )
        super().__init__(
            cid, session, runs_dir, devices, DEVICE_NAMES, TRAY_MACHINE, resolved.task.autonomy.level, say
        )
        self.tray_devices = devices
        self.say(said)

    def _order_view(self) -> list[dict[str, Any]]:
        return [
            {
                "item": p.line.item,
                "target": p.line.target,
                "count": p.line.count,
                "placed": p.placed,
                "not_done": p.given_up,
            }
            for p in self._progress
        ]

    def close(self) -> None:
        """As the base; a clean stop forgets the kept stock (a crash keeps it: see app.tray.stock)."""
        super().close()
        self._stock_file.unlink(missing_ok=True)

    def _stock_view(self) -> dict[str, Any]:
        """Each source's item and count, as this service believes them (its last scans)."""
        return {name: {"item": f.item, "count": f.count} for name, f in self._sources.items()}

    def _start_order(self, body: dict[str, Any]) -> dict[str, Any]:
        if "resume" in body:
            if set(body) != {"resume"}:
                raise Refused("start with resume takes no order: the run folder has it")
            return self._start_resume(body["resume"])
        if "order" not in body:
            raise Refused('start needs an order: {"order": [{"item", "count", "target"}, ...]}')
        task = self._task_for(body)
        if "sources" in body:  # the operator says what the sources hold now (a restock)
            with self._lock:
                self._sources = dict(task.sources)
                save_stock(self._stock_file, self._sources)
        resolved = ResolvedTask(
            path=self.resolved.path,
            task=task,
            cell=self.resolved.cell,
            items=self.resolved.items,
            cell_path=self.resolved.cell_path,
            items_path=self.resolved.items_path,
        )
        log = self._attach(RunLog(self.runs_dir))
        lines = order_lines(resolved)
        note_items_at_start(log.dir, remote_items_report(self.session, self.cell_id, timeout_s=2.0))
        begin_run(log, resolved, lines, {"in_process": False, "connect": self._connect})
        self._run(resolved, lines, log, None)
        return {"run_id": log.run_id}

    def _task_for(self, body: dict[str, Any]) -> TrayTask:
        if not isinstance(body["order"], list) or not body["order"]:
            raise Refused("order must be a non-empty list of lines")
        try:
            if "sources" in body and not isinstance(body["sources"], dict):
                raise Refused("sources must be a mapping of container → {item, count}")
            sources = (
                {str(k): SourceFill.model_validate(v) for k, v in body["sources"].items()}
                if isinstance(body.get("sources"), dict)
                else self._sources
            )
            order = [OrderLineConfig.model_validate(line) for line in body["order"]]
            task = self.resolved.task.model_copy(update={"order": order, "sources": sources})
            type(task).model_validate(task.model_dump())  # the task's own limits (50 lines, …)
            check_order(task, self.resolved.cell, self.resolved.items, "start")
        except ValidationError as e:
            first = e.errors()[0]
            where = ".".join(str(p) for p in first["loc"]) or "payload"
            raise Refused(f"bad order: {where}: {first['msg']}") from None
        except ConfigError as e:
            raise Refused(str(e)) from None
        return task

    def _start_resume(self, run_dir: Any) -> dict[str, Any]:
        if not isinstance(run_dir, str):
            raise Refused("resume must be a run folder path (a string)")
        path = Path(run_dir)
        if not path.is_absolute() and not path.exists():
            path = self.runs_dir / path.name
        try:
            point = read_resume_point(path)
        except (NothingToResume, ConfigError, OSError, ValueError) as e:
            raise Refused(f"cannot resume: {e}") from None
        if point.resolved.cell.cell_id != self.cell_id:
            raise Refused(f"cannot resume: {path} ran on cell {point.resolved.cell.cell_id!r}")
        log = self._attach(RunLog.reopen(point.run_dir))
        begin_run(log, point.resolved, point.lines, {}, point)
        self._run(point.resolved, point.lines, log, point)
        return {"run_id": log.run_id}

    def _run(
        self, resolved: ResolvedTask, lines: list[OrderLine], log: RunLog, resume: ResumePoint | None
    ) -> None:
        clock = time.monotonic
        settings = TraySettings(
            max_retries=resolved.task.retries, wait_in_fault=True, autonomy=resolved.task.autonomy.policy()
        )

        def on_progress(progress: list[LineProgress]) -> None:
            with self._lock:
                self._progress = progress  # the state snapshot shows the live progress

        def execute() -> TrayReport:
            return execute_order(
                resolved,
                lines,
                self.tray_devices,
                log,
                self.controller,
                settings,
                clock,
                self.say,
                resume,
                on_progress,
            )

        self._launch(log, clock, execute, lambda report: self._finish(resolved, lines, log, report))

    def _believe_sources(self, report: TrayReport) -> None:
        """What the sources hold for the next order: what the last scan of each saw, less what
        was placed from it since; a source not scanned, its count less what was placed."""
        with self._lock:
            placed: dict[str, int] = {}
            for p in report.lines:
                placed[p.line.source] = placed.get(p.line.source, 0) + p.placed
            for name, fill in self._sources.items():
                if name in report.source_counts:
                    count = report.source_counts[name]
                else:
                    count = max(0, fill.count - placed.get(name, 0))
                self._sources[name] = fill.model_copy(update={"count": count, "layout": "scattered"})
            save_stock(self._stock_file, self._sources)

    def _finish(
        self, resolved: ResolvedTask, lines: list[OrderLine], log: RunLog, report: TrayReport
    ) -> dict[str, Any]:
        where = remote_items_report(self.session, self.cell_id, timeout_s=2.0)
        at_start = read_items_at_start(log.dir)
        before = at_start if at_start is not None and at_start.get("items") is not None else None
        summary = summarise_run(log.run_id, resolved, where, report, lines, before)
        time_summary(summary, at_start, where)
        log.event("run_finished", success=summary.success, placed=summary.placed, not_done=summary.not_done)
        log.write_summary(asdict(summary))
        self._believe_sources(report)
        return {
            "run_id": log.run_id,
            "success": summary.success,
            "final_state": summary.final_state,
            "not_done": summary.not_done,
        }
