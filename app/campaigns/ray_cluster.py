"""One way to reach Ray for every campaign and training: a private one-machine instance on
127.0.0.1 (``local``) or a running cluster (any other address)."""

from __future__ import annotations

import os
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path
from typing import Any


@contextmanager
def ray_session(address: str, workers: int, temp_dir: Path | None = None) -> Iterator[Any]:
    """Ray, initialised for the block and shut down after it (the ``ray`` module is yielded).
    ``local`` starts a private instance of ``workers`` CPUs bound to 127.0.0.1 with its temp
    files under ``temp_dir`` (default ``.cache/ray``), usage stats off; any other address joins
    that cluster. Without Ray installed: a RuntimeError that says how to get it."""
    os.environ.setdefault("RAY_USAGE_STATS_ENABLED", "0")
    os.environ.setdefault("RAY_ENABLE_WINDOWS_OR_OSX_CLUSTER", "0")
    try:
        import ray
    except ImportError:
        raise RuntimeError("--ray needs Ray: pip install 'scoopcell[ray]' (or run on --workers)") from None
    if address == "local":
        tmp = (temp_dir or Path.cwd() / ".cache" / "ray").resolve()
        tmp.mkdir(parents=True, exist_ok=True)
        ray.init(
            num_cpus=workers,
            include_dashboard=False,
            _node_ip_address="127.0.0.1",
            _temp_dir=str(tmp),
            log_to_driver=False,
        )
    else:
        ray.init(address=address, log_to_driver=False)
    try:
        yield ray
    finally:
        ray.shutdown()
