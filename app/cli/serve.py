"""``scoopcell serve TASK``: the cell controller as a zenoh service until SIGINT/SIGTERM."""

from __future__ import annotations

import argparse
from pathlib import Path

from scoopcell.app.cli.common import (
    EXIT_BAD_INPUT,
    RECORD_HELP,
    ZENOH_CONFIG_HELP,
    Subparsers,
    recording_refused,
    to_stderr,
)
from scoopcell.app.config.kinds import find_config


def register(sub: Subparsers) -> None:
    """Add ``serve`` to the command line."""
    srv = sub.add_parser("serve", help="the cell controller as a service, commanded over zenoh")
    srv.add_argument("config", help="task YAML file: the cell, the items, what the sources hold")
    srv.add_argument("--cell-id", default=None, help="override the cell file's cell_id")
    srv.add_argument(
        "--listen", action="append", default=None, help="zenoh endpoint to listen on (repeatable)"
    )
    srv.add_argument(
        "--connect", action="append", default=None, help="zenoh endpoint of the devices (repeatable)"
    )
    srv.add_argument("--runs-dir", default=None, help="where run folders go (default: the task's runs_dir)")
    srv.add_argument("--record", action="store_true", help=RECORD_HELP)
    srv.add_argument("--zenoh-config", default=None, metavar="FILE", help=ZENOH_CONFIG_HELP)
    srv.set_defaults(func=serve_command)


def serve_command(args: argparse.Namespace) -> int:
    """Serve until signalled; 0 on a clean stop."""
    from scoopcell.app.services.serve_process import run_service_process

    if why := recording_refused(args.record):
        to_stderr(f"scoopcell serve: --record: {why}")
        return EXIT_BAD_INPUT
    return run_service_process(
        find_config(Path(args.config)),
        args.cell_id,
        args.listen,
        args.connect,
        args.runs_dir,
        say=to_stderr,
        record=args.record,
        zenoh_config=args.zenoh_config,
    )
