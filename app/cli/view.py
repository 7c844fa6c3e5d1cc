"""``scoopcell view RUN``: open a recorded run (``--record``) in rerun's viewer — a window where
there is a display, rerun's web viewer on loopback where there is none (or with ``--web``)."""

from __future__ import annotations

import argparse
import contextlib
import os
import signal
import subprocess
import sys
from pathlib import Path

from scoopcell.app.cli.common import EXIT_BAD_INPUT, EXIT_OK, Subparsers, to_stderr


def register(sub: Subparsers) -> None:
    """Add ``view`` to the command line."""
    p = sub.add_parser(
        "view", help="open a recorded run or trial in rerun's viewer (runs recorded with --record)"
    )
    p.add_argument("path", help="a run folder, a trials folder (its recordings/) or a .rrd file")
    p.add_argument("--trial", type=int, default=None, help="trials folder: only this trial's recording")
    p.add_argument(
        "--web", action="store_true", help="serve rerun's web viewer even where there is a display"
    )
    p.add_argument("--bind", default="127.0.0.1", help="web viewer: the address to listen on")
    p.add_argument("--port", type=int, default=9090, help="web viewer: its HTTP port (its data on PORT+786)")
    p.add_argument(
        "--list", action="store_true", help="list the recordings found and their sizes, open nothing"
    )
    p.set_defaults(func=view_command)


def find_recordings(path: Path, trial: int | None = None) -> list[Path]:
    """The recordings at ``path``: the file itself, a run folder's ``recording*.rrd`` (a resumed
    run has one per piece) or a trials folder's ``recordings/trial-*.rrd`` (one with ``trial``).
    ValueError saying what was looked for when there is none."""
    if path.is_file():
        if path.suffix != ".rrd":
            raise ValueError(f"{path}: not a rerun recording (.rrd)")
        return [path]
    if not path.is_dir():
        raise ValueError(f"{path}: no such run folder or recording")
    found = sorted(path.glob("recording*.rrd"))
    trials = path / "recordings"
    if not found and trials.is_dir():
        pattern = f"trial-{trial:04d}.rrd" if trial is not None else "trial-*.rrd"
        found = sorted(trials.glob(pattern))
        if not found and trial is not None:
            raise ValueError(f"{trials}: no recording of trial {trial}")
    if not found:
        raise ValueError(
            f"{path}: no recording here (record a run with --record on run, grasp, serve or trials)"
        )
    return found


def view_command(args: argparse.Namespace) -> int:
    """Open the recordings in rerun's viewer until it is closed (or Ctrl-C for the web one)."""
    from scoopcell.app.runs.recording import RecordingUnavailable, require_rerun

    try:
        found = find_recordings(Path(args.path), args.trial)
    except ValueError as e:
        to_stderr(f"scoopcell view: {e}")
        return EXIT_BAD_INPUT
    if args.list:
        for f in found:
            print(f"{f}  {f.stat().st_size / 1e6:.1f} MB")
        return EXIT_OK
    try:
        require_rerun()
    except RecordingUnavailable as e:
        to_stderr(f"scoopcell view: {e}")
        return EXIT_BAD_INPUT
    web = args.web or not (os.environ.get("DISPLAY") or os.environ.get("WAYLAND_DISPLAY"))
    cmd = [sys.executable, "-m", "rerun"]
    if web:
        cmd += [
            "--web-viewer",
            "--bind",
            args.bind,
            "--web-viewer-port",
            str(args.port),
            "--port",
            str(args.port + 786),
        ]
        to_stderr(f"scoopcell view: rerun's web viewer at http://{args.bind}:{args.port} (Ctrl-C to stop)")
    env = {**os.environ, "RERUN_ANALYTICS": "0"}
    # In a process group of its own: ``python -m rerun`` starts rerun's binary as a child, and
    # both go when we are stopped (SIGTERM or Ctrl-C), never left serving behind us.
    viewer = subprocess.Popen([*cmd, *map(str, found)], env=env, start_new_session=True)

    def stop_viewer(*_: object) -> None:
        with contextlib.suppress(ProcessLookupError):
            os.killpg(viewer.pid, signal.SIGTERM)

    signal.signal(signal.SIGTERM, stop_viewer)
    try:
        return viewer.wait()
    except KeyboardInterrupt:
        stop_viewer()
        viewer.wait(10)
        return EXIT_OK
