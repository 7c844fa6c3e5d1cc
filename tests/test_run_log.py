"""The run folder's event log survives a crash: every event on disk, a torn line ignored."""

from __future__ import annotations

import json
from pathlib import Path

from scoopcell.app.runs.run_log import RunLog, read_events


def test_events_are_on_disk_as_soon_as_written(tmp_path: Path) -> None:
    log = RunLog(tmp_path, run_id="r1")
    log.event("a", x=1)
    log.event("b", y=[1, 2])
    # Read while the log is still open, as a crash would leave it.
    events = read_events(tmp_path / "r1" / "events.jsonl")
    assert [e["kind"] for e in events] == ["a", "b"]
    assert [e["seq"] for e in events] == [1, 2]
    log.write_summary({"ok": True})
    log.close()
    assert json.loads((tmp_path / "r1" / "summary.json").read_text()) == {"ok": True}


def test_torn_last_line_is_ignored(tmp_path: Path) -> None:
    with RunLog(tmp_path, run_id="r2") as log:
        log.event("placed", item="meatball_0")
    path = tmp_path / "r2" / "events.jsonl"
    with path.open("a") as f:
        f.write('{"seq": 2, "kind": "pick')  # the process died mid-write
    events = read_events(path)
    assert len(events) == 1 and events[0]["item"] == "meatball_0"
