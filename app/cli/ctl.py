"""``scoopcell ctl``: what a supervisor does over zenoh, from a terminal.

Each command is one query on ``scoopcell/<cell_id>/cmd/<verb>``; the reply is printed (or, with
``--json``, written as it came). Exit code 0 when the cell accepted the command, 1 when it
refused (the reason is printed), 3 when no controller answered.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path
from typing import Any

import zenoh

from scoopcell.app.cli.common import EXIT_BAD_INPUT, Subparsers, to_stderr
from scoopcell.app.config.loading import ConfigError, read_yaml

EXIT_OK, EXIT_REFUSED, EXIT_NO_ANSWER = 0, 1, 3


def order_payload(path: Path) -> dict[str, Any]:
    """The ``start`` payload of an order file (``order:`` and, optionally, ``sources:``) or of
    a task file (its ``order:`` only; the service knows its sources)."""
    data = read_yaml(path)
    if not isinstance(data, dict) or "order" not in data:
        raise ConfigError(f"{path}: an order file needs an 'order:' list")
    body: dict[str, Any] = {"order": data["order"]}
    if "sources" in data and "kind" not in data:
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
    if state.get("last_summary"):
        s = state["last_summary"]
        out.append(
            f"  last order {s['run_id']}: {'DONE' if s['success'] else 'NOT DONE'} ({s['final_state']})"
        )
    return out


VERBS = ("status", "start", "pause", "resume", "abort", "estop", "confirm", "reset")


def register(sub: Subparsers) -> None:
    """Add ``ctl`` to the command line."""
    ctl_p = sub.add_parser("ctl", help="command a running cell service (what a supervisor does)")
    ctl_p.add_argument("verb", choices=VERBS)
    ctl_p.add_argument("order", nargs="?", default=None, help="start: an order (or task) YAML file")
    ctl_p.add_argument("--resume", default=None, metavar="RUN_DIR", help="start: resume this run instead")
    ctl_p.add_argument(
        "--override", default=None, metavar="OUTCOME", help="confirm: take this outcome instead"
    )
    ctl_p.add_argument("--cell-id", default="cell1")
    ctl_p.add_argument(
        "--connect", action="append", default=None, help="zenoh endpoint of the service (repeatable)"
    )
    ctl_p.add_argument("--timeout-s", type=float, default=5.0)
    ctl_p.add_argument("--json", action="store_true", help="print the reply as it came")
    ctl_p.set_defaults(func=ctl_command)


def ctl_command(args: argparse.Namespace) -> int:
    """Send one command and print the reply; 0 accepted, 1 refused, 3 no answer, 2 bad input."""
    from scoopcell.devices.zenoh_config import ZenohSettings, make_zenoh_config

    body: dict[str, Any] | None = None
    if args.verb == "start":
        if args.resume:
            body = {"resume": args.resume}
        elif args.order:
            body = order_payload(Path(args.order))
        else:
            to_stderr("scoopcell ctl: start needs ORDER.yaml or --resume RUN_DIR")
            return EXIT_BAD_INPUT
    elif args.verb == "confirm" and args.override:
        body = {"override": args.override}
    z = ZenohSettings(connect=args.connect or [], listen=["tcp/127.0.0.1:0"])
    with zenoh.open(make_zenoh_config(z)) as session:
        reply = send(session, args.cell_id, args.verb, body, args.timeout_s)
    if reply is None:
        to_stderr(f"scoopcell ctl: no controller of cell {args.cell_id!r} answered")
        return EXIT_NO_ANSWER
    if args.json:
        print(json.dumps(reply))
        return EXIT_OK if reply.get("ok") else EXIT_REFUSED
    if not reply.get("ok"):
        print(f"refused: {reply.get('error')}")
    elif args.verb != "status":
        print(f"ok: {args.verb}" + (f" (run {reply['run_id']})" if reply.get("run_id") else ""))
    print("\n".join(describe(reply.get("state") or {})))
    return EXIT_OK if reply.get("ok") else EXIT_REFUSED
