"""Serving a simulated cell's nodes until SIGINT/SIGTERM (shared by every system's ``scoopcell sim``)."""

from __future__ import annotations

import signal
import sys
import threading
from typing import Any


def _pace(realtime: float | None) -> str:
    """How the served world is paced, for the start-up line."""
    return "" if realtime is None else f", paced to {realtime:g}× the wall clock"


def _serve_until_signalled(served: Any, sim: Any) -> int:
    """Wait for SIGINT/SIGTERM, then withdraw the nodes and close the world (the caller's
    ``with`` closes the session)."""
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    sys.stdout.flush()
    try:
        stop.wait()
    finally:
        served.close()
        sim.close()
    return 0
