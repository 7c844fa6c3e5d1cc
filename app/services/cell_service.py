"""``scoopcell serve``: the cell controller of any system as a long-running zenoh service.

This is the part every system shares; a system's service (``app.tray.service``,
``app.scoop_grasp.service``) says what ``start`` carries, runs the order on its executor
(over the shared state runner) and summarises it.

Keys (under ``scoopcell/<cell_id>/``):
- ``cmd/{start,pause,resume,abort,estop,status,confirm,reset}`` — queryables, JSON in,
  ``{"ok": bool, "error": str|null, "state": {...}}`` out. ``start`` carries the system's
  order (the tray: ``{"order": [{"item", "count", "target", "per_grasp"?}], "sources"?: …}``
  or ``{"resume": "runs/<run_id>"}``; the scoop grasp: ``{"order": [{"object", "plane"?}]}``);
  ``confirm`` may carry ``{"override": OUTCOME}``.
- ``state`` — the cell's state, published on every change by an advanced publisher with a
  cache (a supervisor joining late gets the current state at once), and answered on a query.
- ``events`` — every transition and event of the order in progress, as written to its
  ``runs/<run_id>/events.jsonl``.

A command that does not fit the state, a malformed payload or an order the cell cannot do is
refused with the reason and changes nothing. Estop is accepted in every state. A device that
vanishes or reports a fault puts a working cell in fault (the arm stopped, the hand holding);
``resume`` is refused until every device is back and well.
"""

from __future__ import annotations

import contextlib
import json
import queue
import threading
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any, Protocol

import zenoh
import zenoh.ext

from scoopcell.app.runs.recording import RunRecording, recording_path
from scoopcell.app.runs.recording_sources import DeviceStreamRecorder
from scoopcell.app.runs.run_log import RunLog
from scoopcell.app.services.device_watch import DeviceStatus, DeviceWatch
from scoopcell.behaviors.cell_machine import CellController, CellState, TaskMachine
from scoopcell.devices.errors import DeviceError

Printer = Callable[[str], None]
MAX_COMMAND_BYTES = 64 * 1024
COMMANDS = ("start", "pause", "resume", "abort", "estop", "status", "confirm", "reset")


class Refused(ValueError):
    """A command the cell will not carry out; the message says why."""


class ServedDevices(Protocol):
    """The zenoh clients of a cell's devices, as a service holds them: the arm (stopped on
    abort, estop and fault), each device by its name (``health()``), and a disconnect."""

    @property
    def arm(self) -> Any: ...

    def disconnect(self) -> None: ...


def ignoring_device_errors(call: Callable[[], None]) -> Callable[[], None]:
    """``call`` with device errors swallowed: stopping a vanished arm must not raise."""

    def run() -> None:
        with contextlib.suppress(DeviceError):
            call()

    return run


def cell_event_logger(
    log: RunLog, clock: Callable[[], float], say: Printer
) -> Callable[[dict[str, Any]], None]:
    """The cell controller's event sink: transitions into the log and on the terminal."""
    t0 = clock()

    def on_cell_event(e: dict[str, Any]) -> None:
        t = round(clock() - t0, 3)
        log.event(e["kind"], state=e["state"], sim_time_s=t)
        if e["kind"] == "transition":
            say(f"[{t:7.2f} s] {e['state']}")

    return on_cell_event


class CellServiceBase:
    """The controller of one cell on zenoh (see the module doc); a system's service subclasses
    it with ``start_fields``, ``_start_order`` and ``_order_view``. ``close`` withdraws it."""

    start_fields: frozenset[str] = frozenset({"order"})
    record_runs: bool = False  # ``serve --record``: each order recorded for rerun in its run folder
    _recording: tuple[DeviceStreamRecorder, RunRecording] | None = None

    def __init__(
        self,
        cell_id: str,
        session: zenoh.Session,
        runs_dir: Path,
        devices: ServedDevices,
        device_names: tuple[str, ...],
        task_machine: TaskMachine,
        autonomy_level: str,
        say: Printer | None = None,
    ) -> None:
        self.cell_id = cell_id
        self.session = session
        self.runs_dir = runs_dir
        self.say = say or (lambda line: None)
        self.devices = devices
        self.device_names = device_names
        self._autonomy_level = autonomy_level
        self._lock = threading.RLock()  # the service's own fields; never held across a zenoh call
        self._command_lock = threading.Lock()  # one supervisor command at a time
        # Everything this service puts on zenoh goes through one publisher thread: no zenoh
        # call is ever made from inside a state-machine callback or a zenoh callback.
        self._outbox: queue.Queue[tuple[str, bytes] | None] = queue.Queue()
        self._state_dirty = threading.Event()
        self._seq = 0
        self._log: RunLog | None = None
        self._runner: threading.Thread | None = None
        self._last_summary: dict[str, Any] | None = None
        self.controller = CellController(
            stop_arm=ignoring_device_errors(devices.arm.stop),
            task_machine=task_machine,
            on_event=self._on_cell_event,
        )
        prefix = f"scoopcell/{cell_id}"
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
        self.watch = DeviceWatch(session, cell_id, device_names, self._on_device)
        self._publisher_thread = threading.Thread(target=self._publisher, name="publisher", daemon=True)
        self._publisher_thread.start()
        self.publish_state()

    # -- what a system's service says ----------------------------------------------------------
    def _start_order(self, body: dict[str, Any]) -> dict[str, Any]:
        """Check the ``start`` payload (Refused with the reason), begin a run folder and
        ``_launch`` the order; the reply's extra fields (``run_id``)."""
        raise NotImplementedError

    def _order_view(self) -> list[dict[str, Any]]:
        """The order in progress, line by line, as the state snapshot shows it."""
        raise NotImplementedError

    def _stock_view(self) -> dict[str, Any]:
        """What the service believes its sources hold (none by default; called under the lock)."""
        return {}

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
                "order": self._order_view(),
                "stock": self._stock_view(),
                "devices": {n: s.as_dict() for n, s in self.watch.status().items()},
                "autonomy": self._autonomy_level,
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
        if log is not None and self._order_running():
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
        if ok and verb != "status":  # a query or a refusal changes nothing: published on change only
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
        fields = {"start": self.start_fields, "confirm": frozenset({"override"})}.get(verb, frozenset())
        unknown = set(body) - fields
        if unknown:
            allowed = sorted(fields) or ["none"]
            raise Refused(
                f"{verb} takes no field {', '.join(sorted(map(str, unknown)))} (fields: {', '.join(allowed)})"
            )
        return body

    def _apply(self, verb: str, body: dict[str, Any]) -> dict[str, Any]:
        ctl = self.controller
        if verb == "status":
            return {}
        if verb == "start":
            state = ctl.state_name
            if state not in (CellState.IDLE, CellState.DONE) or self._order_running():
                raise Refused(f"cannot start while {state if not state.startswith('running') else 'running'}")
            problems = self.watch.problems()
            if problems:
                raise Refused(f"cannot start: {'; '.join(problems)}")
            return self._start_order(body)
        if verb == "estop":
            reply = ctl.command("estop")
            self.say("ESTOP")
        elif verb == "confirm":
            override = body.get("override")
            if override is not None and not isinstance(override, str):
                raise Refused("override must be an outcome name (a string)")
            reply = ctl.command("confirm", override)
        elif verb == "resume":
            state = ctl.state_name
            if state in (CellState.FAULT, CellState.ESTOPPED):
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
        for name in self.device_names:
            try:
                problem = getattr(self.devices, name).health()
            except DeviceError as e:
                problem = f"does not answer ({e})"
            if problem:
                out.append(f"the {name}: {problem}")
        return out

    def _order_running(self) -> bool:
        return self._runner is not None and self._runner.is_alive()

    # -- running an order -----------------------------------------------------------------
    def _attach(self, log: RunLog) -> RunLog:
        """Every event of the run also goes out on ``events`` and refreshes ``state``; with
        ``record_runs``, the run and its devices' streams are recorded in its folder."""
        log.listeners.append(lambda line: self._outbox.put(("events", line.encode())))
        log.listeners.append(lambda line: self.publish_state())
        if self.record_runs:
            recording = RunRecording(recording_path(log.dir), log.run_id)
            log.listeners.append(recording.event_line)
            streams = DeviceStreamRecorder(self.session, self.cell_id, recording, time.monotonic)
            self._recording = (streams, recording)
        return log

    def _close_recording(self) -> None:
        if self._recording is not None:
            streams, recording = self._recording
            self._recording = None
            streams.close()
            recording.close()

    def _launch(
        self,
        log: RunLog,
        clock: Callable[[], float],
        execute: Callable[[], Any],
        finish: Callable[[Any], dict[str, Any] | None],
    ) -> None:
        """Start the cell and run ``execute()`` (the system's executor, blocking until the cell
        rests) on a thread of its own; ``finish(report)`` then writes the summary (its return
        is the state's ``last_summary``). A controller bug leaves the cell stopped, not running."""
        self._log = log
        self.controller.on_event = _chain(cell_event_logger(log, clock, self.say), self._on_cell_event)
        reply = self.controller.command("start")
        if not reply.ok:
            log.close()
            self._close_recording()
            raise Refused(reply.error or "cannot start")

        def work() -> None:
            report: Any = None
            try:
                report = execute()
            except Exception as e:
                log.event("controller_error", error=f"{type(e).__name__}: {e}")
                self.controller.command("abort")
                if self.controller.state_name == CellState.ABORTING:
                    self.controller.fire("stopped")
            finally:
                try:
                    if report is not None:
                        last = finish(report)
                        with self._lock:
                            self._last_summary = last
                except Exception as e:  # the order ended; its summary could not be made
                    log.event("controller_error", error=f"summary: {type(e).__name__}: {e}")
                finally:
                    log.close()
                    self._close_recording()
                    self.publish_state()

        self._runner = threading.Thread(target=work, name="order", daemon=True)
        self._runner.start()

    def wait_idle(self, timeout_s: float) -> bool:
        """Block until no order runs (tests, shutdown)."""
        r = self._runner
        if r is not None:
            r.join(timeout_s)
            return not r.is_alive()
        return True

    def close(self) -> None:
        """Estop a working cell, then withdraw every key."""
        if self.controller.working or self.controller.state_name in (CellState.HOMING, CellState.RECOVERING):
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
