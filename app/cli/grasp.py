"""``scoopcell grasp BENCH --object NAME``: one Soft ScoopGripper scoop grasp with a run folder."""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from scoopcell.app.cli.common import (
    EXIT_BAD_INPUT,
    EXIT_FAILED,
    EXIT_OK,
    RECORD_HELP,
    Subparsers,
    recording_refused,
    to_stderr,
)
from scoopcell.app.config.kinds import find_config


def register(sub: Subparsers) -> None:
    """Add ``grasp`` to the command line."""
    gr = sub.add_parser("grasp", help="one Soft ScoopGripper scoop grasp on the SSG bench (thesis ch. 3)")
    gr.add_argument("config", help="SSG bench file, e.g. config/cells/ssg_iiwa.yaml")
    gr.add_argument("--object", required=True, help="an object of the objects file, e.g. spring_clamp")
    gr.add_argument(
        "--objects",
        default=None,
        help="objects file (default config/objects/table_3_3.yaml, thesis Table 3.3)",
    )
    gr.add_argument("--plane", choices=["table", "wall", "auto"], default="table")
    gr.add_argument("--against-wall", action="store_true", help="put the object against the wall")
    gr.add_argument("--yaw-deg", type=float, default=0.0, help="the object's yaw on the table")
    gr.add_argument("--seed", type=int, default=0)
    gr.add_argument("--runs-dir", default="runs")
    gr.add_argument("--connect", action="append", default=None, help="drive a bench served elsewhere")
    gr.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    gr.add_argument("--record", action="store_true", help=RECORD_HELP)
    gr.set_defaults(func=grasp_command)


def grasp_command(args: argparse.Namespace) -> int:
    """Grasp once and print the outcome and the states it went through."""
    from scoopcell.app.config.loading import ConfigError
    from scoopcell.app.config.objects import load_object_set, pick_objects
    from scoopcell.app.scoop_grasp.run import run_grasp

    if why := recording_refused(args.record):
        to_stderr(f"scoopcell grasp: --record: {why}")
        return EXIT_BAD_INPUT
    try:
        objects = load_object_set(args.objects)
        pick_objects(objects, [args.object], "scoopcell grasp: --object")
    except ConfigError as e:
        to_stderr(str(e))
        return EXIT_BAD_INPUT
    s = run_grasp(
        find_config(Path(args.config)),
        objects[args.object],
        args.plane,
        args.against_wall,
        math.radians(args.yaw_deg),
        args.seed,
        Path(args.runs_dir),
        args.connect,
        find_config(Path(args.objects)).resolve() if args.objects else None,
        record=args.record,
    )
    if args.json:
        print(json.dumps(s))
    else:
        why = "" if s["success"] else f" (in {s['failed_in']}: {s['reason']})"
        print(
            f"scoop grasp of the {s['object']}: {s['outcome']}{why}; plane {s['plane']}; {s['duration_s']} s"
        )
        print(f"  states: {' → '.join(f'{st}:{o}' for st, o in s['trace'])}")
        print(f"  run folder {Path(args.runs_dir) / s['run_id']}")
    return EXIT_OK if s["success"] else EXIT_FAILED
