"""``scoopcell sim CELL|TASK``: the simulated cell of the file's ``kind:`` as zenoh device nodes
(one process, one world) until SIGINT/SIGTERM."""

from __future__ import annotations

import argparse
from pathlib import Path

from scoopcell.app.cli.common import EXIT_BAD_INPUT, ZENOH_CONFIG_HELP, Subparsers, realtime_factor, to_stderr
from scoopcell.app.config.kinds import find_config, read_kind


def register(sub: Subparsers) -> None:
    """Add ``sim`` to the command line."""
    sim = sub.add_parser(
        "sim", help="serve the simulated cell's devices as zenoh nodes (one process, one world)"
    )
    sim.add_argument("config", help="cell YAML file, or a task file whose item is placed in its source")
    sim.add_argument("--cell-id", default=None, help="override the cell file's cell_id")
    sim.add_argument(
        "--listen", action="append", default=None, help="zenoh endpoint to listen on (repeatable)"
    )
    sim.add_argument(
        "--connect",
        action="append",
        default=None,
        help="zenoh endpoint to connect to (repeatable): the controller's, where its access control "
        "must know the cell's identity (a listener cannot identify who it connected to)",
    )
    sim.add_argument("--seed", type=int, default=None, help="the scene's seed (default: the file's)")
    sim.add_argument("--gui", action="store_true", help="open PyBullet's window")
    sim.add_argument("--zenoh-config", default=None, metavar="FILE", help=ZENOH_CONFIG_HELP)
    sim.add_argument(
        "--realtime",
        nargs="?",
        type=realtime_factor,
        const=1.0,
        default=None,
        metavar="FACTOR",
        help="pace simulated time to FACTOR × the wall clock (1.0 when no FACTOR is given; 0.5 is "
        "slow motion); without it the cell runs as fast as the CPU allows",
    )
    sim.add_argument(
        "--object",
        action="append",
        default=None,
        help="SSG bench: an object of the objects file to put on the table (repeatable)",
    )
    sim.add_argument("--objects", default=None, help="SSG bench: objects file (default: Table 3.3's)")
    sim.add_argument(
        "--case",
        default=None,
        help="declutter cell: the test-case file whose objects are put on the table "
        "(default: config/declutter/test_cases/test-01-novel.txt)",
    )
    sim.set_defaults(func=sim_command)


def sim_command(args: argparse.Namespace) -> int:
    """Serve the tray cell or the SSG bench, as the file's kind says."""
    path = find_config(Path(args.config))
    if read_kind(path) == "scoop_grasp":
        from scoopcell.app.config.loading import ConfigError
        from scoopcell.app.config.objects import load_object_set, pick_objects
        from scoopcell.app.scoop_grasp.sim_process import run_ssg_sim_process

        try:
            known = load_object_set(args.objects)
            names = pick_objects(known, args.object, "scoopcell sim: --object") if args.object else []
        except ConfigError as e:
            to_stderr(str(e))
            return EXIT_BAD_INPUT
        return run_ssg_sim_process(
            path,
            args.cell_id,
            args.listen,
            args.gui,
            args.seed,
            [known[n] for n in names],
            realtime=args.realtime,
            say=to_stderr,
            zenoh_config=args.zenoh_config,
            connect=args.connect,
        )
    if read_kind(path) == "declutter":
        return _declutter_sim(path, args)
    if args.object:
        to_stderr(
            "scoopcell sim: --object places SSG bench objects; a tray cell's food comes from its task file"
        )
        return EXIT_BAD_INPUT
    from scoopcell.app.tray.sim_process import run_sim_process

    return run_sim_process(
        path,
        args.cell_id,
        args.listen,
        args.gui,
        args.seed,
        realtime=args.realtime,
        say=to_stderr,
        zenoh_config=args.zenoh_config,
        connect=args.connect,
    )


def _declutter_sim(path: Path, args: argparse.Namespace) -> int:
    """Serve a declutter cell with a test case on its table."""
    from scoopcell.app.config.loading import ConfigError
    from scoopcell.app.config.objects import load_object_set
    from scoopcell.app.declutter.scenes import TestCaseError, read_test_case
    from scoopcell.app.declutter.sim_process import run_declutter_sim_process

    try:
        objects = load_object_set(args.objects or find_config(Path("config/objects/table_5_1.yaml")))
        case = read_test_case(
            find_config(Path(args.case or "config/declutter/test_cases/test-01-novel.txt")), set(objects)
        )
    except (ConfigError, TestCaseError, OSError) as e:
        to_stderr(str(e))
        return EXIT_BAD_INPUT
    return run_declutter_sim_process(
        path,
        args.cell_id,
        args.listen,
        args.gui,
        args.seed,
        objects,
        case,
        realtime=args.realtime,
        say=to_stderr,
        zenoh_config=args.zenoh_config,
        connect=args.connect,
    )
