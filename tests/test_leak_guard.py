"""The suite's own guard: a test that leaves a zenoh session open or a non-daemon thread
running fails, named, and the run still ends by itself."""

from __future__ import annotations

import subprocess
import sys
import textwrap
from pathlib import Path

from tests.conftest import ROOT

LEAKY = """
import threading

import zenoh

from scoopcell.devices.zenoh_config import loopback_settings, make_zenoh_config
from tests.peers.zenoh_helpers import free_port


def test_closes_its_session():
    with zenoh.open(make_zenoh_config(loopback_settings(listen_port=free_port()))):
        pass


def test_leaks_a_session():
    zenoh.open(make_zenoh_config(loopback_settings(listen_port=free_port())))


def test_leaks_a_thread():
    threading.Thread(target=threading.Event().wait, args=(7.0,), name="sleeper").start()
"""


def test_a_leaked_session_or_thread_fails_its_test_by_name(tmp_path: Path) -> None:
    (tmp_path / "test_leaky.py").write_text(textwrap.dedent(LEAKY))
    r = subprocess.run(
        [
            sys.executable,
            "-m",
            "pytest",
            "-p",
            "tests.leak_guard",
            "-p",
            "no:cacheprovider",
            "-q",
            "--rootdir",
            str(tmp_path),
            str(tmp_path / "test_leaky.py"),
        ],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=120,
    )
    out = r.stdout + r.stderr
    assert r.returncode == 1, out
    assert "test_leaks_a_session leaks: 1 zenoh session(s) left open" in out
    assert "test_leaks_a_thread leaks: non-daemon thread(s) still running: sleeper" in out
    assert "ERROR at teardown of test_closes_its_session" not in out
    assert "3 passed, 2 errors" in out  # the leaks fail at teardown
    assert "zenoh sessions still open at the end, opened by: test_leaky.py::test_leaks_a_session" in out
