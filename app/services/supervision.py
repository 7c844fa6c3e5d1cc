"""A supervisor's side of the cell service, shared by ``scoopcell ctl`` and the operator panel:
one command as one zenoh query on ``scoopcell/<cell_id>/cmd/<verb>``, the start payload of an
order file, readable lines of a state snapshot."""

from __future__ import annotations

import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import yaml
import zenoh

from scoopcell.app.config.loading import ConfigError, read_yaml

VERBS = ("status", "start", "pause", "resume", "abort", "estop", "confirm", "reset")


def order_body(data: Any, where: str) -> dict[str, Any]:
    """The ``start`` payload of an order document (``order:`` and, optionally, ``sources:``)
    or of a task document (its ``order:`` only; the service knows its sources)."""
    if not isinstance(data, dict) or "order" not in data:
        raise ConfigError(f"{where}: an order file needs an 'order:' list")
    body: dict[str, Any] = {"order": data["order"]}
    if "sources" in data and "kind" not in data:
        body["sources"] = data["sources"]
    return body


def order_payload(path: Path) -> dict[str, Any]:
    """The ``start`` payload of an order (or task) YAML file."""
    return order_body(read_yaml(path), str(path))


def order_payload_from_text(text: str, where: str = "order") -> dict[str, Any]:
    """The ``start`` payload of an order document given as YAML (or JSON) text."""
    try:
        data = yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ConfigError(f"{where}: not YAML: {e}") from None
    return order_body(data, where)


def send(
    session: zenoh.Session, cell_id: str, verb: str, body: dict[str, Any] | None, timeout_s: float
) -> dict[str, Any] | None:
    """One command; the controller's reply, None when none came."""
    payload = json.dumps(body).encode() if body else b""
    for reply in session.get(f"scoopcell/{cell_id}/cmd/{verb}", payload=payload, timeout=timeout_s):
        if reply.ok is not None:
            return json.loads(reply.ok.payload.to_bytes())
    return None


def _order_line(line: dict[str, Any]) -> str:
    """One line of the order in progress: a tray line (items placed of the count) or a grasp
    line (the object, the plane, how it went)."""
    if "item" in line:
        return f"{line['placed']}/{line['count']} {line['item']} → {line['target']}" + (
            f" ({line['not_done']} not done)" if line["not_done"] else ""
        )
    how = line.get("outcome") or "to do"
    if line.get("failed_in"):
        how += f" in {line['failed_in']}: {line.get('reason')}"
    return f"{line.get('object')} on the {line.get('plane')}: {how}"


def describe(state: dict[str, Any]) -> list[str]:
    """Readable lines of a state snapshot."""
    out = [
        f"cell {state.get('cell_id')}: {state.get('state')}"
        + (" (pause requested)" if state.get("pause_requested") else "")
    ]
    if state.get("fault"):
        out.append(f"  fault: {state['fault']}")
    if state.get("waiting"):
        w = state["waiting"]
        out.append(
            f"  waiting for confirm: {w['state']} → {w['outcome']} (or override: {', '.join(w['allowed'])})"
        )
    if state.get("run_id"):
        out.append(f"  run {state['run_id']}")
    out += [f"  {_order_line(line)}" for line in state.get("order") or []]
    bad = {n: d for n, d in (state.get("devices") or {}).items() if not d["present"] or d["error"]}
    for n, d in bad.items():
        out.append(f"  device {n}: {'not present' if not d['present'] else d['error']}")
    stock = state.get("stock") or {}
    if stock:  # what the service believes its sources hold (its last scans)
        out.append("  stock: " + ", ".join(f"{n} {f['count']} {f['item']}" for n, f in stock.items()))
    if state.get("last_summary"):
        s = state["last_summary"]
        out.append(
            f"  last order {s['run_id']}: {'DONE' if s['success'] else 'NOT DONE'} ({s['final_state']})"
        )
    return out


def _json_of(sample: zenoh.Sample) -> dict[str, Any] | None:
    """A sample's JSON object, None for anything else (a supervisor never trusts a payload)."""
    try:
        data = json.loads(sample.payload.to_bytes())
    except (ValueError, UnicodeDecodeError):
        return None
    return data if isinstance(data, dict) else None


class CellWatch:
    """Follows a cell over a zenoh session without commanding it: its state (the publisher's
    cached state at once, then every change), each event as it comes and, when asked, the
    camera frames (JPEG bytes) of its devices. The callbacks run on zenoh's threads: they must
    be quick."""

    def __init__(
        self,
        session: zenoh.Session,
        cell_id: str,
        on_state: Callable[[dict[str, Any]], None],
        on_event: Callable[[dict[str, Any]], None],
        on_frame: Callable[[str, bytes], None] | None = None,
    ) -> None:
        prefix = f"scoopcell/{cell_id}"

        def state(sample: zenoh.Sample) -> None:
            if (data := _json_of(sample)) is not None:
                on_state(data)

        def event(sample: zenoh.Sample) -> None:
            if (data := _json_of(sample)) is not None:
                on_event(data)

        self._subs: list[Any] = [
            zenoh.ext.declare_advanced_subscriber(
                session,
                f"{prefix}/state",
                state,
                history=zenoh.ext.HistoryConfig(detect_late_publishers=True),
            ),
            session.declare_subscriber(f"{prefix}/events", event),
        ]
        if on_frame is not None:

            def frame(sample: zenoh.Sample) -> None:
                device = str(sample.key_expr).split("/")[-2]  # scoopcell/<cell>/dev/<device>/frame
                on_frame(device, sample.payload.to_bytes())

            self._subs.append(session.declare_subscriber(f"{prefix}/dev/*/frame", frame))

    def close(self) -> None:
        """Stop following (the session stays open)."""
        for sub in self._subs:
            sub.undeclare()
        self._subs = []


def describe_event(event: dict[str, Any]) -> str:
    """One readable line of an event: its simulated time when it has one, its kind, its fields."""
    t = event.get("sim_time_s")
    skip = {"seq", "wall_time", "kind", "sim_time_s"}
    fields = " ".join(f"{k}={json.dumps(v)}" for k, v in event.items() if k not in skip)
    return (f"[{t:8.2f} s] " if isinstance(t, int | float) else " " * 13) + f"{event.get('kind')} {fields}"
