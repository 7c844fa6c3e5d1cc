"""What every verb of the command line shares: the exit codes, the parser class that exits 2 on
bad arguments, and argument types that refuse bad values with the reason."""

from __future__ import annotations

import argparse
import sys
from collections.abc import Callable
from typing import Any, NoReturn

EXIT_OK, EXIT_FAILED, EXIT_BAD_INPUT = 0, 1, 2
Subparsers = Any  # argparse's sub-parser action (a private class)


class DefaultsHelpFormatter(argparse.HelpFormatter):
    """Each option's help ends with its default — unless it has none worth saying (None, a
    flag's False, an empty list) or the help text already says it."""

    def _get_help_string(self, action: argparse.Action) -> str | None:
        text = action.help or ""
        d = action.default
        if (
            "default" in text
            or d is None
            or d is False
            or d == []
            or d is argparse.SUPPRESS
            or action.option_strings == []
        ):
            return text
        return f"{text} (default: {d})" if text else f"default: {d}"


class Parser(argparse.ArgumentParser):
    """argparse with exit code 2 (bad input) and the usage on standard error on a bad argument;
    each option's help text shows its default."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        kwargs.setdefault("formatter_class", DefaultsHelpFormatter)
        super().__init__(*args, **kwargs)

    def error(self, message: str) -> NoReturn:
        self.print_usage(sys.stderr)
        self.exit(EXIT_BAD_INPUT, f"{self.prog}: error: {message}\n")


def positive_int(text: str) -> int:
    """An integer ≥ 1 (0 and negatives are refused, not read as "all" or "none")."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, not {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be at least 1, not {value}")
    return value


ZENOH_CONFIG_HELP = (
    "a native zenoh JSON5 config (TLS, user-password authentication, access control) merged "
    "under our settings, e.g. config/zenoh/secure/controller.json5"
)


def realtime_factor(text: str) -> float:
    """A real-time factor > 0 (1.0 the wall clock's pace, 0.5 slow motion)."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, not {text!r}") from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"must be > 0, not {value}")
    return value


def to_stderr(line: str) -> None:
    """Progress and diagnostics go to standard error; standard output is for results."""
    print(line, file=sys.stderr, flush=True)


Say = Callable[[str], None]


RECORD_HELP = "record the run for rerun's viewer (recording.rrd in the run folder; scoopcell view RUN_DIR)"


def recording_refused(record: bool) -> str | None:
    """Why ``--record`` cannot be honoured (rerun-sdk missing), None when it can or is not asked."""
    if not record:
        return None
    from scoopcell.app.runs.recording import RecordingUnavailable, require_rerun

    try:
        require_rerun()
    except RecordingUnavailable as e:
        return str(e)
    return None
