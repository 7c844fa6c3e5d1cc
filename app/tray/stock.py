"""What a tray service believes its sources hold, kept beside its runs (``stock-<cell>.json``)
so that a controller killed and started again goes on from its last scans, not from the task
file's first fill. A clean stop removes the file: the next service starts from the task file
(a new shift, pans filled as the file says)."""

from __future__ import annotations

import json
import time
from pathlib import Path

from pydantic import ValidationError

from scoopcell.app.tray.task import SourceFill


def stock_path(runs_dir: Path, cell_id: str) -> Path:
    """Where the stock of cell ``cell_id`` is kept."""
    return runs_dir / f"stock-{cell_id}.json"


def save_stock(path: Path, sources: dict[str, SourceFill]) -> None:
    """Write the stock atomically (a crash leaves the old file or the new one)."""
    path.parent.mkdir(parents=True, exist_ok=True)
    body = {"saved_at": time.time(), "sources": {k: v.model_dump(mode="json") for k, v in sources.items()}}
    tmp = path.with_suffix(".tmp")
    tmp.write_text(json.dumps(body, indent=1))
    tmp.replace(path)


def load_stock(path: Path, configured: dict[str, SourceFill]) -> tuple[dict[str, SourceFill], str]:
    """The kept stock when it fits the configured sources (the same containers and items),
    else the configured one; with a line saying which, and why."""
    if not path.exists():
        return dict(configured), "stock from the task file"
    try:
        raw = json.loads(path.read_text())["sources"]
        kept = {str(k): SourceFill.model_validate(v) for k, v in raw.items()}
    except (OSError, ValueError, KeyError, TypeError, ValidationError) as e:
        return dict(configured), f"stock from the task file ({path} unreadable: {type(e).__name__})"
    if {k: v.item for k, v in kept.items()} != {k: v.item for k, v in configured.items()}:
        return dict(configured), f"stock from the task file ({path} is for other sources)"
    counts = ", ".join(f"{k} {v.count}" for k, v in kept.items())
    return kept, f"stock as last seen ({path}: {counts}); send sources with an order after a restock"
