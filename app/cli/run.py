"""``scoopcell run TASK``: one tray order end to end (default: the simulated tray assembly),
with a run folder; ``--resume RUN_DIR`` continues a run that did not finish."""

from __future__ import annotations

import argparse
import json
from dataclasses import asdict
from pathlib import Path
from typing import Any

from scoopcell.app.cli.common import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_OK,
    RECORD_HELP,
    ZENOH_CONFIG_HELP,
    Subparsers,
    recording_refused,
    to_stderr,
)
from scoopcell.app.config.kinds import find_config

DEFAULT_TASK = Path("config/tasks/tray_assembly.yaml")


def register(sub: Subparsers) -> None:
    """Add ``run`` to the command line."""
    run = sub.add_parser("run", help="run a tray order from a task YAML file (default: the simulated tray)")
    run.add_argument("config", nargs="?", default=str(DEFAULT_TASK), help="task YAML file")
    run.add_argument("--seed", type=int, default=None, help="override the task's seed")
    run.add_argument(
        "--runs-dir", default=None, help="where to create the run folder (default: the task's runs_dir)"
    )
    run.add_argument("--gui", action="store_true", help="open the PyBullet window to watch")
    run.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    run.add_argument("--quiet", action="store_true", help="no progress lines")
    run.add_argument(
        "--connect",
        action="append",
        default=None,
        metavar="ENDPOINT",
        help="the devices are served elsewhere (scoopcell sim / scoopcell device) at this zenoh endpoint",
    )
    run.add_argument(
        "--resume", default=None, metavar="RUN_DIR", help="continue an unfinished run (e.g. after a crash)"
    )
    run.add_argument("--record", action="store_true", help=RECORD_HELP)
    run.add_argument("--zenoh-config", default=None, metavar="FILE", help=ZENOH_CONFIG_HELP)
    run.set_defaults(func=run_command)


def run_command(args: argparse.Namespace) -> int:
    """Run (or resume) the order and print its summary."""
    from scoopcell.app.services.presence import DevicesNotFound
    from scoopcell.app.tray.resume import NothingToResume, read_resume_point
    from scoopcell.app.tray.run import run_tray_task
    from scoopcell.app.tray.task import load_task
    from scoopcell.devices.zenoh_config import loopback_settings

    say = to_stderr if not args.quiet else (lambda line: None)
    if why := recording_refused(args.record):
        to_stderr(f"scoopcell run: --record: {why}")
        return EXIT_BAD_INPUT
    resume = None
    if args.resume:
        try:
            resume = read_resume_point(Path(args.resume))
        except NothingToResume as e:
            to_stderr(f"scoopcell run: cannot resume: {e}")
            return EXIT_BAD_INPUT
        resolved = resume.resolved
        runs_dir = resume.run_dir.parent
        say(
            f"scoopcell run: resuming {resume.run_dir.name} ({resume.remaining} item(s) left; "
            f"it stopped in {resume.interrupted_state or 'its start'})"
        )
    else:
        resolved = load_task(find_config(Path(args.config)), overrides={"seed": args.seed})
        runs_dir = Path(args.runs_dir or resolved.task.runs_dir)
        wanted = ", ".join(f"{o.count} {o.item} → {o.target}" for o in resolved.task.order)
        say(f"scoopcell run: {wanted} (seed {resolved.task.seed})")
    try:
        summary = run_tray_task(
            resolved,
            runs_dir,
            gui=args.gui,
            printer=say,
            connect=args.connect,
            resume=resume,
            record=args.record,
            zenoh_settings=loopback_settings().with_endpoints(config_file=args.zenoh_config),
        )
    except DevicesNotFound as e:
        to_stderr(f"scoopcell run: {e}")
        return EXIT_FAILED
    if args.json:
        print(json.dumps(asdict(summary)))
    else:
        print("\n".join(describe_summary(summary, runs_dir)))
    return EXIT_OK if summary.success else EXIT_FAILED


def describe_summary(summary: Any, runs_dir: Path) -> list[str]:
    """A tray run's summary as the lines an operator reads."""
    out = [f"{'DONE' if summary.success else 'NOT DONE'}: the tray order ended {summary.final_state}"]
    for line in summary.order:
        out.append(f"  {line['placed']}/{line['wanted']} {line['item']} in the {line['target']}")
    for target, kinds in summary.placed.items():
        for k, v in kinds.items():
            if not any(o["item"] == k and o["target"] == target for o in summary.order):
                out.append(f"  also {v} {k} in the {target} (not ordered there)")
    lost = [name for name, where in summary.items_final.items() if where in ("dropped", "gripper")]
    if lost:
        out.append(f"  lost on the way: {', '.join(f'{n} ({summary.items_final[n]})' for n in lost)}")
    out += [f"  not done: {nd}" for nd in summary.not_done]
    out.append(
        f"  simulated {summary.sim_time_s:.1f} s in {summary.wall_time_s:.1f} s wall "
        f"(x{summary.realtime_factor:.1f}); run folder {runs_dir / summary.run_id}"
    )
    return out
