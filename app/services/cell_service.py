"""``scoopcell serve``: the cell controller as a long-running zenoh service.

Keys (under ``scoopcell/<cell_id>/``):
- ``cmd/{start,pause,resume,abort,estop,status,confirm,reset}`` — queryables, JSON in,
  ``{"ok": bool, "error": str|null, "state": {...}}`` out. ``start`` carries a tray order
  (``{"order": [{"item", "count", "target", "per_grasp"?}], "sources"?: {...}}``) or
  ``{"resume": "runs/<run_id>"}``; ``confirm`` may carry ``{"override": OUTCOME}``.
- ``state`` — the cell's state, published on every change by an advanced publisher with a
  cache (a supervisor joining late gets the current state at once), and answered on a query.
- ``events`` — every transition, pick, place and fault of the order in progress, as written
  to its ``runs/<run_id>/events.jsonl``.

A command that does not fit the state, a malformed payload or an order the cell cannot do is
refused with the reason and changes nothing. Estop is accepted in every state. A device that
vanishes or reports a fault puts a working cell in fault (the arm stopped, the gripper
holding); ``resume`` is refused until every device is back and well.
"""

from __future__ import annotations

import contextlib
import json
import queue
import threading
import time
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import Any

import zenoh
import zenoh.ext
from pydantic import ValidationError

from scoopcell.app.config.loading import ConfigError
from scoopcell.app.runs.run_log import RunLog
from scoopcell.app.services.device_watch import DeviceStatus, DeviceWatch
from scoopcell.app.tray.resume import NothingToResume, ResumePoint, read_resume_point
from scoopcell.app.tray.run import (
    begin_run,
    cell_event_logger,
    execute_order,
    ignoring_device_errors,
    order_lines,
    remote_items_report,
    summarise_run,
)
from scoopcell.app.tray.sim_service import DEVICE_NAMES, CellClients
from scoopcell.app.tray.task import OrderLineConfig, ResolvedTask, SourceFill, check_order
from scoopcell.behaviors.cell_machine import CellController
from scoopcell.behaviors.tray.executor import TrayReport, TraySettings
from scoopcell.behaviors.tray.machine import TRAY_MACHINE
from scoopcell.devices.errors import DeviceError
from scoopcell.devices.zenoh_client import ArmClient, CameraClient, ForceTorqueClient, GripperClient

Printer = Callable[[str], None]
MAX_COMMAND_BYTES = 64 * 1024
COMMANDS = ("start", "pause", "resume", "abort", "estop", "status", "confirm", "reset")
# The fields each command takes (all optional except what ``start`` checks itself).
COMMAND_FIELDS: dict[str, frozenset[str]] = {
    "start": frozenset({"order", "sources", "resume"}),
    "confirm": frozenset({"override"}),
}


class Refused(ValueError):
    """A command the cell will not carry out; the message says why."""


class CellService:
    """The controller of one cell on zenoh (see the module doc). ``close`` withdraws it."""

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
        self.cell_id = resolved.cell.cell_id
        self.session = session
        self.runs_dir = runs_dir
        self.say = say or (lambda line: None)
        self._lock = threading.RLock()  # the service's own fields; never held across a zenoh call
        self._command_lock = threading.Lock()  # one supervisor command at a time
        # Everything this service puts on zenoh goes through one publisher thread: no zenoh
        # call is ever made from inside a state-machine callback or a zenoh callback.
        self._outbox: queue.Queue[tuple[str, bytes] | None] = queue.Queue()
        self._state_dirty = threading.Event()
        self._seq = 0
        self._log: RunLog | None = None
        self._runner: threading.Thread | None = None
        self._progress: list[Any] = []
        self._last_summary: dict[str, Any] | None = None
        # What the sources hold, as far as this service knows (the config, less what it placed).
        self._sources: dict[str, SourceFill] = dict(resolved.task.sources)
        call_timeout_s = resolved.cell.zenoh.call_timeout_s
        cid = self.cell_id
        self.devices = CellClients(
            arm=ArmClient(session, cid, "arm", call_timeout_s),
            gripper=GripperClient(session, cid, "gripper", call_timeout_s),
            camera=CameraClient(session, cid, "camera", call_timeout_s),
            ft=ForceTorqueClient(session, cid, "ft", call_timeout_s),
        )
        self.controller = CellController(
            stop_arm=ignoring_device_errors(self.devices.arm.stop),
            task_machine=TRAY_MACHINE,
            on_event=self._on_cell_event,
        )
        prefix = f"scoopcell/{cid}"
        self._events_pub = session.declare_publisher(
            f"{prefix}/events", encoding=zenoh.Encoding.APPLICATION_JSON
        )
        self._state_pub = zenoh.ext.declare_advanced_publisher(
            session,
            f"{prefix}/state",
            encoding=zenoh.Encoding.APPLICATION_JSON,
            cache=zenoh.ext.CacheConfig(max_samples=1),
            publisher_detection=True,
        )
        self._state_q = session.declare_queryable(f"{prefix}/state", self._on_state_query)
        self._cmd_q = session.declare_queryable(f"{prefix}/cmd/*", self._on_command)
        self.watch = DeviceWatch(session, cid, DEVICE_NAMES, self._on_device)
        self._publisher_thread = threading.Thread(target=self._publisher, name="publisher", daemon=True)
        self._publisher_thread.start()
        self.publish_state()

    # -- state --------------------------------------------------------------------------
    def snapshot(self) -> dict[str, Any]:
        """The cell's state as a supervisor sees it."""
        with self._lock:
            gate = self.controller.gate.pending
            return {
                "cell_id": self.cell_id,
                "seq": self._seq,
                "state": self.controller.state_name,
                "task_state": self.controller.task_state,
                "pause_requested": self.controller.pause_requested,
                "waiting": gate.as_dict() if gate is not None else None,
                "fault": self.controller.fault_reason,
                "run_id": self._log.run_id if self._log is not None else None,
                "order": [
                    {
                        "item": p.line.item,
                        "target": p.line.target,
                        "count": p.line.count,
                        "placed": p.placed,
                        "not_done": p.given_up,
                    }
                    for p in self._progress
                ],
                "devices": {n: s.as_dict() for n, s in self.watch.status().items()},
                "autonomy": self.resolved.task.autonomy.level,
                "last_summary": self._last_summary,
            }

    def publish_state(self) -> None:
        """Have the current state published (every change calls this; quick, never blocks:
        the publisher thread takes a fresh snapshot and puts it)."""
        self._state_dirty.set()
        self._outbox.put(("state", b""))

    def _publisher(self) -> None:
        while True:
            item = self._outbox.get()
            if item is None:
                return
            key, payload = item
            try:
                if key == "events":
                    self._events_pub.put(payload)
                elif self._state_dirty.is_set():  # a burst of changes: one snapshot
                    self._state_dirty.clear()
                    with self._lock:
                        self._seq += 1
                        body = json.dumps(self.snapshot()).encode()
                    self._state_pub.put(body)
            except Exception as e:  # a closing session must not kill the thread
                self.say(f"publication failed: {e}")

    def _on_state_query(self, query: zenoh.Query) -> None:
        try:
            query.reply(query.key_expr, json.dumps(self.snapshot()).encode())
        finally:
            query.drop()  # the final reply: the asker need not wait for its timeout

    def _event(self, kind: str, **data: Any) -> None:
        """An event outside any order (a device change while idle): on zenoh only."""
        self._outbox.put(("events", json.dumps({"kind": kind, **data}).encode()))

    def _on_cell_event(self, e: dict[str, Any]) -> None:
        self.publish_state()  # the run's own logger writes the event; the state changed

    def _on_device(self, name: str, status: DeviceStatus) -> None:
        self._log_or_publish("device", device=name, **status.as_dict())
        if not status.well:
            reason = (
                f"the {name} {'is not present' if not status.present else 'reports: ' + str(status.error)}"
            )
            # Off zenoh's thread: the fault stops the arm through a zenoh call.
            threading.Thread(target=self._fault, args=(reason,), daemon=True).start()
        self.publish_state()

    def _fault(self, reason: str) -> None:
        if self.controller.raise_fault(reason):
            self._log_or_publish("fault", error=reason, source="device watch")
            self.say(f"fault: {reason}")
        self.publish_state()

    def _log_or_publish(self, kind: str, **data: Any) -> None:
        log = self._log
        if log is not None and self._runner is not None and self._runner.is_alive():
            log.event(kind, **data)
        else:
            self._event(kind, **data)

    # -- commands -----------------------------------------------------------------------
    def _on_command(self, query: zenoh.Query) -> None:
        verb = str(query.key_expr).rsplit("/", 1)[-1]
        raw = query.payload.to_bytes() if query.payload is not None else b""
        try:
            reply = self.handle(verb, raw)
            query.reply(query.key_expr, json.dumps(reply).encode())
        finally:
            query.drop()  # the final reply: the asker need not wait for its timeout

    def handle(self, verb: str, raw: bytes) -> dict[str, Any]:
        """One supervisor command: the JSON reply (``ok``, ``error``, ``state``)."""
        try:
            body = self._parse(verb, raw)
            with self._command_lock:
                extra = self._apply(verb, body)
            ok, error = True, None
        except Refused as e:
            ok, error, extra = False, str(e), {}
        self.publish_state()
        return {"ok": ok, "error": error, "state": self.snapshot(), **extra}

    def _parse(self, verb: str, raw: bytes) -> dict[str, Any]:
        if verb not in COMMANDS:
            raise Refused(f"unknown command {verb!r} (known: {', '.join(COMMANDS)})")
        if len(raw) > MAX_COMMAND_BYTES:
            raise Refused(f"payload of {len(raw)} bytes exceeds {MAX_COMMAND_BYTES}")
        if not raw.strip():
            return {}
        try:
            body = json.loads(raw)
        except (UnicodeDecodeError, ValueError) as e:
            raise Refused(f"payload is not JSON: {e}") from None
        if not isinstance(body, dict):
            raise Refused(f"payload must be a JSON object, not {type(body).__name__}")
        unknown = set(body) - COMMAND_FIELDS.get(verb, frozenset())
        if unknown:
            allowed = sorted(COMMAND_FIELDS.get(verb, frozenset())) or ["none"]
            raise Refused(
                f"{verb} takes no field {', '.join(sorted(map(str, unknown)))} (fields: {', '.join(allowed)})"
            )
        return body

    def _apply(self, verb: str, body: dict[str, Any]) -> dict[str, Any]:
        ctl = self.controller
        if verb == "status":
            return {}
        if verb == "estop":
            reply = ctl.command("estop")
            self.say("ESTOP")
        elif verb == "start":
            return self._start(body)
        elif verb == "confirm":
            override = body.get("override")
            if override is not None and not isinstance(override, str):
                raise Refused("override must be an outcome name (a string)")
            reply = ctl.command("confirm", override)
        elif verb == "resume":
            state = ctl.state_name
            if state in ("fault", "estopped"):
                if not self._order_running():
                    raise Refused(f"no order to resume while {state}; send reset")
                problems = self.watch.problems() or self._ask_health()
                if problems:
                    raise Refused(f"cannot resume: {'; '.join(problems)}")
            reply = ctl.command("resume")
        else:
            reply = ctl.command(verb)
        if not reply.ok:
            raise Refused(reply.error or f"cannot {verb}")
        return {}

    def _ask_health(self) -> list[str]:
        """Ask every device now (the health topic may not have caught up with a fault)."""
        out = []
        for name in DEVICE_NAMES:
            try:
                problem = getattr(self.devices, name).health()
            except DeviceError as e:
                problem = f"does not answer ({e})"
            if problem:
                out.append(f"the {name}: {problem}")
        return out

    def _order_running(self) -> bool:
        return self._runner is not None and self._runner.is_alive()

    def _start(self, body: dict[str, Any]) -> dict[str, Any]:
        state = self.controller.state_name
        if state not in ("idle", "done") or self._order_running():
            raise Refused(f"cannot start while {state if not state.startswith('running') else 'running'}")
        problems = self.watch.problems()
        if problems:
            raise Refused(f"cannot start: {'; '.join(problems)}")
        if "resume" in body:
            if set(body) != {"resume"}:
                raise Refused("start with resume takes no order: the run folder has it")
            return self._start_resume(body["resume"])
        if "order" not in body:
            raise Refused('start needs an order: {"order": [{"item", "count", "target"}, ...]}')
        task = self._task_for(body)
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
        begin_run(log, resolved, lines, {"in_process": False, "connect": self._connect})
        self._launch(resolved, lines, log, None)
        return {"run_id": log.run_id}

    def _task_for(self, body: dict[str, Any]) -> Any:
        if not isinstance(body["order"], list) or not body["order"]:
            raise Refused("order must be a non-empty list of lines")
        try:
            sources = (
                {str(k): SourceFill.model_validate(v) for k, v in body["sources"].items()}
                if isinstance(body.get("sources"), dict)
                else self._sources
            )
            if "sources" in body and not isinstance(body["sources"], dict):
                raise Refused("sources must be a mapping of container → {item, count}")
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
        self._launch(point.resolved, point.lines, log, point)
        return {"run_id": log.run_id}

    def _attach(self, log: RunLog) -> RunLog:
        """Every event of the run also goes out on ``events`` and refreshes ``state``."""
        log.listeners.append(lambda line: self._outbox.put(("events", line.encode())))
        log.listeners.append(lambda line: self.publish_state())
        return log

    def _launch(
        self, resolved: ResolvedTask, lines: list[Any], log: RunLog, resume: ResumePoint | None
    ) -> None:
        self._log = log
        clock = time.monotonic
        self.controller.on_event = _chain(cell_event_logger(log, clock, self.say), self._on_cell_event)
        settings = TraySettings(
            max_retries=resolved.task.retries, wait_in_fault=True, autonomy=resolved.task.autonomy.policy()
        )
        reply = self.controller.command("start")
        if not reply.ok:
            log.close()
            raise Refused(reply.error or "cannot start")

        def work() -> None:
            report: TrayReport | None = None
            try:
                report = self._execute(resolved, lines, log, settings, clock, resume)
            except Exception as e:  # a controller bug must leave the cell stopped, not running
                log.event("controller_error", error=f"{type(e).__name__}: {e}")
                self.controller.command("abort")
                if self.controller.state_name == "aborting":
                    self.controller.fire("stopped")
            finally:
                self._finish(resolved, lines, log, report)

        self._runner = threading.Thread(target=work, name="order", daemon=True)
        self._runner.start()

    def _execute(
        self,
        resolved: ResolvedTask,
        lines: list[Any],
        log: RunLog,
        settings: TraySettings,
        clock: Callable[[], float],
        resume: ResumePoint | None,
    ) -> TrayReport:
        def on_progress(progress: list[Any]) -> None:
            with self._lock:
                self._progress = progress  # the state snapshot shows the live progress

        return execute_order(
            resolved,
            lines,
            self.devices,
            log,
            self.controller,
            settings,
            clock,
            self.say,
            resume,
            on_progress,
        )

    def _finish(
        self, resolved: ResolvedTask, lines: list[Any], log: RunLog, report: TrayReport | None
    ) -> None:
        try:
            if report is not None:
                where = remote_items_report(self.session, self.cell_id, timeout_s=2.0)
                summary = summarise_run(log.run_id, resolved, where, report, lines)
                log.event(
                    "run_finished", success=summary.success, placed=summary.placed, not_done=summary.not_done
                )
                log.write_summary(asdict(summary))
                with self._lock:
                    self._last_summary = {
                        "run_id": log.run_id,
                        "success": summary.success,
                        "final_state": summary.final_state,
                        "not_done": summary.not_done,
                    }
                    for p in report.lines:  # what is left in the sources for the next order
                        fill = self._sources.get(p.line.source)
                        if fill is not None:
                            self._sources[p.line.source] = fill.model_copy(
                                update={"count": max(0, fill.count - p.placed), "layout": "scattered"}
                            )
        finally:
            log.close()
            self.publish_state()

    def wait_idle(self, timeout_s: float) -> bool:
        """Block until no order runs (tests, shutdown)."""
        r = self._runner
        if r is not None:
            r.join(timeout_s)
            return not r.is_alive()
        return True

    def close(self) -> None:
        """Estop a working cell, then withdraw every key."""
        if self.controller.working or self.controller.state_name in ("homing", "recovering"):
            self.controller.command("estop")
        self.watch.close()
        self._outbox.put(None)  # the publisher drains what is queued, then ends
        self._publisher_thread.join(5.0)
        for undeclare in (
            self._cmd_q.undeclare,
            self._state_q.undeclare,
            self._state_pub.undeclare,
            self._events_pub.undeclare,
        ):
            with contextlib.suppress(Exception):
                undeclare()
        self.devices.disconnect()


def _chain(*sinks: Callable[[dict[str, Any]], None]) -> Callable[[dict[str, Any]], None]:
    def run(e: dict[str, Any]) -> None:
        for s in sinks:
            s(e)

    return run
