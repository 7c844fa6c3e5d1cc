"""Serving a simulated cell's nodes until SIGINT/SIGTERM (shared by every system's ``scoopcell sim``)."""

from __future__ import annotations

import signal
import sys
import threading

import zenoh


def _serve_until_signalled(served, session: zenoh.Session, sim) -> int:  # type: ignore[no-untyped-def]
    """Wait for SIGINT/SIGTERM, then withdraw the nodes, close the session and the world."""
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    sys.stdout.flush()
    try:
        stop.wait()
    finally:
        served.close()
        session.close()
        sim.close()
    return 0
