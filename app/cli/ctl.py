"""``scoopcell ctl``: what a supervisor does over zenoh, from a terminal.

Each command is one query on ``scoopcell/<cell_id>/cmd/<verb>``; the reply is printed (or, with
``--json``, written as it came). Exit code 0 when the cell accepted the command, 1 when it
refused (the reason is printed), 3 when no controller answered.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import zenoh

from scoopcell.app.cli.common import EXIT_BAD_INPUT, ZENOH_CONFIG_HELP, Subparsers, to_stderr
from scoopcell.app.services.supervision import (
    VERBS,
    CellWatch,
    describe,
    describe_event,
    order_payload,
    send,
)

EXIT_OK, EXIT_REFUSED, EXIT_NO_ANSWER = 0, 1, 3


def register(sub: Subparsers) -> None:
    """Add ``ctl`` to the command line."""
    ctl_p = sub.add_parser("ctl", help="command a running cell service (what a supervisor does)")
    ctl_p.add_argument(
        "verb", choices=(*VERBS, "watch"), help="a command, or watch: follow state and events live"
    )
    ctl_p.add_argument("order", nargs="?", default=None, help="start: an order (or task) YAML file")
    ctl_p.add_argument("--resume", default=None, metavar="RUN_DIR", help="start: resume this run instead")
    ctl_p.add_argument(
        "--override", default=None, metavar="OUTCOME", help="confirm: take this outcome instead"
    )
    ctl_p.add_argument("--cell-id", default="cell1")
    ctl_p.add_argument(
        "--connect", action="append", default=None, help="zenoh endpoint of the service (repeatable)"
    )
    ctl_p.add_argument("--timeout-s", type=float, default=5.0, help="how long to wait for an answer")
    ctl_p.add_argument("--zenoh-config", default=None, metavar="FILE", help=ZENOH_CONFIG_HELP)
    ctl_p.add_argument("--json", action="store_true", help="print the reply (watch: each message) as it came")
    ctl_p.add_argument(
        "--until",
        default=None,
        metavar="STATE",
        help="watch: stop when the cell reaches this state (e.g. done, fault); otherwise until Ctrl-C",
    )
    ctl_p.set_defaults(func=ctl_command)


def ctl_command(args: argparse.Namespace) -> int:
    """Send one command and print the reply; 0 accepted, 1 refused, 3 no answer, 2 bad input."""
    from scoopcell.devices.zenoh_config import ZenohSettings, make_zenoh_config

    if args.verb == "watch":
        return watch_cell(args)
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
    z = ZenohSettings(connect=args.connect or [], listen=["tcp/127.0.0.1:0"], config_file=args.zenoh_config)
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


def watch_cell(args: argparse.Namespace) -> int:
    """``ctl watch``: print the cell's state when it changes and each event as it comes, until
    Ctrl-C or ``--until STATE``; 0, or 3 when no state came within ``--timeout-s``."""
    import queue
    import signal
    import threading

    from scoopcell.devices.zenoh_config import ZenohSettings, make_zenoh_config

    inbox: queue.Queue[tuple[str, dict[str, Any]]] = queue.Queue()
    stop = threading.Event()
    previous = signal.signal(signal.SIGINT, lambda *_: stop.set())
    z = ZenohSettings(connect=args.connect or [], listen=["tcp/127.0.0.1:0"], config_file=args.zenoh_config)
    try:
        with zenoh.open(make_zenoh_config(z)) as session:
            watch = CellWatch(
                session,
                args.cell_id,
                on_state=lambda s: inbox.put(("state", s)),
                on_event=lambda e: inbox.put(("event", e)),
            )
            try:
                return _print_until(inbox, stop, args)
            finally:
                watch.close()
    finally:
        signal.signal(signal.SIGINT, previous)


def _print_until(inbox: Any, stop: Any, args: argparse.Namespace) -> int:
    import queue

    shown: list[str] = []
    got_state = False
    deadline = time.monotonic() + args.timeout_s
    ending_at: float | None = None
    while not stop.is_set():
        if ending_at is not None and time.monotonic() > ending_at:
            return EXIT_OK
        try:
            what, msg = inbox.get(timeout=0.1)
        except queue.Empty:
            if not got_state and time.monotonic() > deadline:
                to_stderr(f"scoopcell ctl: no state of cell {args.cell_id!r} came")
                return EXIT_NO_ANSWER
            continue
        if args.json:
            print(json.dumps({what: msg}), flush=True)
        elif what == "event":
            print(describe_event(msg), flush=True)
        else:  # the lines of the state that changed (the first: the cell's state, always)
            lines = describe(msg)
            new = [ln for k, ln in enumerate(lines) if k == 0 or ln not in shown]
            if lines[:1] != shown[:1] or len(new) > 1:
                print("\n".join(new), flush=True)
            shown = lines
        if what == "state":
            got_state = True
            if args.until and msg.get("state") == args.until and ending_at is None:
                # state and events are separate keys: the events that led here may come just
                # after the state; print what arrives in the next half second, then stop
                ending_at = time.monotonic() + 0.5
    return EXIT_OK
