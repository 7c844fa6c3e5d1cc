"""A pytest plugin that keeps the suite from hanging: a test that leaves a zenoh session open or
a non-daemon thread running fails with its name, SIGUSR1 dumps every thread's stack (the
Makefile's timeout sends it before it kills a hung run), and an interpreter that does not exit
within ``EXIT_GRACE_S`` of the summary prints the stacks and exits with pytest's status."""

from __future__ import annotations

import faulthandler
import os
import signal
import sys
import threading
import time
from collections.abc import Iterator
from typing import Any

import pytest
import zenoh

EXIT_GRACE_S = 60.0
THREAD_GRACE_S = 5.0
_open_sessions: list[tuple[zenoh.Session, str]] = []
_real_open = zenoh.open
_current_test = ["(collection)"]
_EXIT_STATUS = pytest.StashKey[int]()


def _tracked_open(*args: Any, **kwargs: Any) -> zenoh.Session:
    session = _real_open(*args, **kwargs)
    _open_sessions.append((session, _current_test[0]))
    return session


def still_open_sessions() -> list[str]:
    """The tests whose zenoh sessions are still open (closed ones are forgotten)."""
    _open_sessions[:] = [(s, t) for s, t in _open_sessions if not s.is_closed()]
    return [t for _, t in _open_sessions]


def _foreign_threads(before: set[int]) -> list[threading.Thread]:
    return [
        t
        for t in threading.enumerate()
        if t.ident not in before and not t.daemon and t is not threading.main_thread() and t.is_alive()
    ]


def pytest_configure(config: pytest.Config) -> None:
    zenoh.open = _tracked_open  # type: ignore[assignment]
    if hasattr(signal, "SIGUSR1"):
        faulthandler.register(signal.SIGUSR1, all_threads=True)


@pytest.fixture(autouse=True)
def _no_leaks(request: pytest.FixtureRequest) -> Iterator[None]:
    """Fails the test (at teardown, named) when it leaves a zenoh session or a thread behind."""
    before_threads = {t.ident for t in threading.enumerate() if t.ident is not None}
    before_sessions = len(still_open_sessions())
    _current_test[0] = request.node.nodeid
    yield
    _current_test[0] = "(between tests)"
    deadline = time.monotonic() + THREAD_GRACE_S
    leaked = _foreign_threads(before_threads)
    while leaked and time.monotonic() < deadline:
        for t in leaked:
            t.join(max(0.0, deadline - time.monotonic()))
        leaked = _foreign_threads(before_threads)
    sessions = still_open_sessions()[before_sessions:]
    problems = []
    if sessions:
        problems.append(f"{len(sessions)} zenoh session(s) left open")
    if leaked:
        problems.append("non-daemon thread(s) still running: " + ", ".join(t.name for t in leaked))
    if problems:
        pytest.fail(f"{request.node.nodeid} leaks: {'; '.join(problems)}", pytrace=False)


def pytest_sessionfinish(session: pytest.Session, exitstatus: int) -> None:
    session.config.stash[_EXIT_STATUS] = int(exitstatus)
    left = still_open_sessions()
    if left:
        print(
            f"\nzenoh sessions still open at the end, opened by: {', '.join(sorted(set(left)))}",
            file=sys.stderr,
        )
        session.exitstatus = pytest.ExitCode.TESTS_FAILED


def pytest_unconfigure(config: pytest.Config) -> None:
    status = config.stash.get(_EXIT_STATUS, 1)

    def watchdog() -> None:
        time.sleep(EXIT_GRACE_S)
        print(
            f"\nthe interpreter did not exit {EXIT_GRACE_S:.0f} s after the tests: stacks follow",
            file=sys.stderr,
        )
        faulthandler.dump_traceback(all_threads=True)
        os._exit(status or 1)  # a hang is a failure, even after every test passed

    threading.Thread(target=watchdog, name="exit-watchdog", daemon=True).start()
