"""The ``scoopcell`` command line: each verb is a module of ``app.cli`` that registers its own
sub-command.

Exit codes: 0 success, 1 a failure at run time (the task was not done), 2 bad input (bad
arguments or configuration; the message names the file and the field).
"""

from __future__ import annotations

import os
import sys
from importlib.metadata import PackageNotFoundError, version

from scoopcell.app.cli import (
    calibrate,
    ctl,
    declutter,
    design,
    device,
    diagram,
    grasp,
    panel,
    plan,
    primitives,
    render,
    run,
    serve,
    sim,
    trials,
    view,
)
from scoopcell.app.cli.common import EXIT_BAD_INPUT, Parser
from scoopcell.app.config.loading import ConfigError
from scoopcell.devices.zenoh_config import ZenohConfigError

VERBS = (
    run,
    serve,
    ctl,
    panel,
    trials,
    view,
    plan,
    grasp,
    design,
    primitives,
    declutter,
    sim,
    device,
    render,
    diagram,
    calibrate,
)


def package_version() -> str:
    """The installed distribution's version (``unknown`` when run from an uninstalled tree)."""
    try:
        return version("scoopcell")
    except PackageNotFoundError:
        return "unknown"


def build_parser() -> Parser:
    """The argument parser of every subcommand."""
    p = Parser(
        prog="scoopcell", description="Cell controller for soft-rigid scoop grippers (thesis systems)."
    )
    p.add_argument("--version", action="version", version=f"scoopcell {package_version()}")
    sub = p.add_subparsers(dest="command", required=True, parser_class=Parser)
    for verb in VERBS:
        verb.register(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    """Entry point of the ``scoopcell`` console script."""
    args = build_parser().parse_args(argv)
    try:
        return int(args.func(args))
    except (ConfigError, ZenohConfigError) as e:
        print(f"scoopcell: bad configuration:\n{e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrokenPipeError:  # the reader went away (`scoopcell ctl status | head -1`): not an error
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # so the exit flush is quiet
        return 0


if __name__ == "__main__":
    sys.exit(main())
