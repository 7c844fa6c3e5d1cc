"""``scoopcell ctl``: what a supervisor does over zenoh, from a terminal.

Each command is one query on ``scoopcell/<cell_id>/cmd/<verb>``; the reply is printed (or, with
``--json``, written as it came). Exit code 0 when the cell accepted the command, 1 when it
refused (the reason is printed), 3 when no controller answered.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import zenoh

from app.config import ConfigError, read_yaml

EXIT_OK, EXIT_REFUSED, EXIT_NO_ANSWER = 0, 1, 3


def order_payload(path: Path) -> dict[str, Any]:
    """The ``start`` payload of an order file (``order:`` and, optionally, ``sources:``) or of
    a task file (its ``order:`` only; the service knows its sources)."""
    data = read_yaml(path)
    if not isinstance(data, dict) or "order" not in data:
        raise ConfigError(f"{path}: an order file needs an 'order:' list")
    body: dict[str, Any] = {"order": data["order"]}
    if "sources" in data and "task" not in data:
        body["sources"] = data["sources"]
    return body


def send(
    session: zenoh.Session, cell_id: str, verb: str, body: dict[str, Any] | None, timeout_s: float
) -> dict[str, Any] | None:
    """One command; the controller's reply, None when none came."""
    payload = json.dumps(body).encode() if body else b""
    for reply in session.get(f"scoopcell/{cell_id}/cmd/{verb}", payload=payload, timeout=timeout_s):
        if reply.ok is not None:
            return json.loads(reply.ok.payload.to_bytes())
    return None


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
    for line in state.get("order") or []:
        out.append(
            f"  {line['placed']}/{line['count']} {line['item']} → {line['target']}"
            + (f" ({line['not_done']} not done)" if line["not_done"] else "")
        )
    bad = {n: d for n, d in (state.get("devices") or {}).items() if not d["present"] or d["error"]}
    for n, d in bad.items():
        out.append(f"  device {n}: {'not present' if not d['present'] else d['error']}")
    if state.get("last_summary"):
        s = state["last_summary"]
        out.append(
            f"  last order {s['run_id']}: {'DONE' if s['success'] else 'NOT DONE'} ({s['final_state']})"
        )
    return out
