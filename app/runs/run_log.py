"""The run folder: an append-only event log, the resolved config and a summary.

``runs/<run_id>/events.jsonl`` gets one JSON object per line, flushed and fsync'd per event,
so a crash at any instant leaves every earlier event readable; ``read_events`` ignores a torn
last line. ``summary.json`` and ``config.json`` are written atomically (temp file + rename).
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any


def new_run_id(prefix: str = "run") -> str:
    """A sortable, unique run id: UTC time to the millisecond plus the process id."""
    t = time.time()
    return (
        f"{prefix}-{time.strftime('%Y%m%d-%H%M%S', time.gmtime(t))}-{int(t * 1000) % 1000:03d}-{os.getpid()}"
    )


def write_json_atomic(path: Path, data: Any) -> None:
    """Write JSON to ``path`` via a temp file and rename, so readers never see half a file."""
    tmp = path.with_suffix(path.suffix + ".tmp")
    with tmp.open("w", encoding="utf-8") as f:
        json.dump(data, f, indent=2, default=_jsonable)
        f.flush()
        os.fsync(f.fileno())
    tmp.replace(path)


def _jsonable(obj: Any) -> Any:
    try:
        import numpy as np

        if isinstance(obj, np.ndarray):
            return obj.tolist()
        if isinstance(obj, np.generic):
            return obj.item()
    except ImportError:  # pragma: no cover
        pass
    raise TypeError(f"not JSON serialisable: {type(obj).__name__}")


class RunLog:
    """An open run folder. Use as a context manager; every ``event`` is on disk when it returns."""

    def __init__(self, runs_dir: Path, run_id: str | None = None) -> None:
        self.run_id = run_id or new_run_id()
        self.dir = runs_dir / self.run_id
        self.dir.mkdir(parents=True, exist_ok=False)
        self._f = (self.dir / "events.jsonl").open("a", encoding="utf-8")
        self._seq = 0
        self.listeners: list[Callable[[str], None]] = []  # called with each event's JSON line

    @classmethod
    def reopen(cls, run_dir: Path) -> RunLog:
        """Continue an existing run folder (``--resume``): a torn last line left by a crash is
        cut off first, so the next event starts on a line of its own; numbering goes on."""
        path = run_dir / "events.jsonl"
        if not path.is_file():
            raise FileNotFoundError(f"{run_dir}: no events.jsonl (not a run folder)")
        data = path.read_bytes()
        keep = data.rfind(b"\n") + 1  # everything up to the last complete line
        if keep < len(data):
            with path.open("r+b") as f:
                f.truncate(keep)
        log = cls.__new__(cls)
        log.run_id = run_dir.name
        log.dir = run_dir
        events = read_events(path)
        log._seq = int(events[-1]["seq"]) if events else 0
        log._f = path.open("a", encoding="utf-8")
        log.listeners = []
        return log

    def event(self, kind: str, **data: Any) -> str:
        """Append one event ``{"seq", "wall_time", "kind", ...data}`` and sync it to disk;
        returns its JSON line (without the newline), e.g. to publish it as well."""
        self._seq += 1
        rec = {"seq": self._seq, "wall_time": time.time(), "kind": kind, **data}
        line = json.dumps(rec, default=_jsonable)
        self._f.write(line + "\n")
        self._f.flush()
        os.fsync(self._f.fileno())
        for listener in self.listeners:
            listener(line)
        return line

    def write_config(self, resolved: dict[str, Any]) -> None:
        """Store the fully resolved configuration the run used."""
        write_json_atomic(self.dir / "config.json", resolved)

    def write_summary(self, summary: dict[str, Any]) -> None:
        """Store the run's summary."""
        write_json_atomic(self.dir / "summary.json", summary)

    def close(self) -> None:
        """Close the event log."""
        if not self._f.closed:
            self._f.close()

    def __enter__(self) -> RunLog:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def read_events(path: Path) -> list[dict[str, Any]]:
    """All complete events of an ``events.jsonl``; a torn (partial) last line is skipped."""
    out = []
    with path.open(encoding="utf-8") as f:
        lines = f.readlines()
    for i, line in enumerate(lines):
        try:
            out.append(json.loads(line))
        except json.JSONDecodeError:
            if i == len(lines) - 1:
                break
            raise
    return out
