"""What a run folder says about an order a controller did not finish (it crashed, was killed,
lost its machine): the exact configuration it ran with, how far each order line got, and what
the cell was doing at the end — enough for ``scoopcell run --resume`` and a service's
``start {"resume": ...}`` to go on with what is left.

Only ``placed`` and ``line_given_up`` events count as done: an item picked but not placed when
the controller died is still to do (the recovery puts it back in its source if the scoops
still hold it, and the scan finds it again).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

from scoopcell.app.config.loading import CellFile, ConfigError
from scoopcell.app.runs.run_log import read_events
from scoopcell.app.tray.task import ResolvedTask, TrayTask
from scoopcell.behaviors.tray.executor import LineProgress, OrderLine
from scoopcell.planners.tray.cell_spec import ItemCatalogue


class NothingToResume(ValueError):
    """The run folder is not resumable (missing, finished, or its world died with it)."""


@dataclass(frozen=True)
class ResumePoint:
    """Where an unfinished run stopped."""

    run_dir: Path
    resolved: ResolvedTask
    lines: list[OrderLine]
    progress: list[LineProgress]
    interrupted_state: str | None  # the task state the controller was last in
    in_hand: int  # items the last grasp was expected to hold
    devices: dict[str, Any]  # how the run reached its devices (``connect`` endpoints)

    @property
    def remaining(self) -> int:
        """Items of the order still to place."""
        return sum(p.remaining for p in self.progress)


def resolved_from_config(config: dict[str, Any], where: Path) -> ResolvedTask:
    """The ResolvedTask a run folder's ``config.json`` holds (no files re-read)."""
    try:
        return ResolvedTask(
            path=Path(config["task_file"]),
            task=TrayTask.model_validate(_with_kind(config["task"], legacy_field="task")),
            cell=CellFile.model_validate(_with_kind(config["cell"])),
            items=ItemCatalogue.model_validate(config["items"]),
            cell_path=Path(config["cell_file"]),
            items_path=Path(config["items_file"]),
        )
    except (KeyError, ValueError) as e:
        raise ConfigError(f"{where}: not a run configuration: {e}") from None


def _with_kind(section: Any, legacy_field: str | None = None) -> Any:
    """A run folder written before files named their system (``task: tray_assembly``, no
    ``kind`` in the cell) still resumes: the section gets ``kind: tray``."""
    if not isinstance(section, dict) or "kind" in section:
        return section
    out = {k: v for k, v in section.items() if k != legacy_field}
    return {"kind": "tray", **out}


def read_resume_point(run_dir: Path) -> ResumePoint:
    """Read a run folder; NothingToResume when there is nothing left to do there."""
    import json

    cfg_path, events_path = run_dir / "config.json", run_dir / "events.jsonl"
    if not cfg_path.is_file() or not events_path.is_file():
        raise NothingToResume(f"{run_dir}: not a run folder (needs config.json and events.jsonl)")
    config = json.loads(cfg_path.read_text(encoding="utf-8"))
    resolved = resolved_from_config(config, cfg_path)
    devices = dict(config.get("devices", {}))
    events = read_events(events_path)
    started = next((e for e in events if e.get("kind") == "run_started"), None)
    if started is None:
        raise NothingToResume(f"{run_dir}: the run never started its order")
    if any(e.get("kind") == "run_finished" for e in events):
        raise NothingToResume(f"{run_dir}: the run finished; nothing to resume")
    if devices.get("in_process"):
        raise NothingToResume(
            f"{run_dir}: this run hosted its simulated cell in its own process, and the world "
            "died with it; resumable runs reach their devices over zenoh "
            "(scoopcell sim ... and scoopcell run ... --connect ENDPOINT)"
        )
    lines = [OrderLine(**line) for line in started["order"]]
    progress = [LineProgress(line) for line in lines]
    state: str | None = None
    in_hand = 0
    for e in events:
        kind = e.get("kind")
        if kind == "placed" and "line" in e:
            progress[int(e["line"])].placed += int(e["count"])
        elif kind == "placed_retracted" and "line" in e:  # seen back in the source after all
            progress[int(e["line"])].placed -= int(e["count"])
        elif kind == "line_given_up" and "line" in e:
            progress[int(e["line"])].given_up += int(e["not_done"])
        elif kind == "strategy" and "expect_items" in e:
            in_hand = int(e["expect_items"])
        elif kind == "transition" and str(e.get("state", "")).startswith("running_"):
            state = str(e["state"]).split("_", 1)[1]
    return ResumePoint(run_dir, resolved, lines, progress, state, in_hand, devices)
