"""``scoopcell demos`` (``generate``: synthetic demonstrations on the simulated bench;
``record``: a teleoperated demonstration, live in the PyBullet GUI or replayed from its input
file, or one by freedrive on the real UR5) and ``scoopcell primitives fit`` (the two object models, the trajectory models and the
shape CNN from a dataset). The bodies are imported when a command runs (torch only for fit)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from scoopcell.app.cli.common import EXIT_BAD_INPUT, EXIT_OK, Subparsers
from scoopcell.app.config.kinds import find_config


def register(sub: Subparsers) -> None:
    """Add ``demos`` and ``primitives`` to the command line."""
    de = sub.add_parser("demos", help="demonstrations for the grasp primitives (thesis ch. 4)")
    what = de.add_subparsers(dest="demos_what", required=True)
    ge = what.add_parser("generate", help="synthetic demonstrations on the simulated bench (kept if held)")
    ge.add_argument("config", help="demonstrations file, e.g. config/primitives/demos_synthetic.yaml")
    ge.add_argument("--out", default="runs/primitives/demos", help="dataset folder (default: %(default)s)")
    ge.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    ge.add_argument("--ray", default=None, metavar="ADDRESS", help="run the attempts on a Ray cluster")
    ge.add_argument("--json", action="store_true", help="print the counts as one JSON object")
    ge.set_defaults(func=generate_command)
    re = what.add_parser("record", help="a teleoperated demonstration on the simulated bench")
    re.add_argument(
        "--cell", default="config/cells/ssg_ur5_primitives.yaml", help="bench file (default: %(default)s)"
    )
    re.add_argument(
        "--objects",
        default="config/objects/primitives_train.yaml",
        help="objects file (default: %(default)s)",
    )
    re.add_argument("--object", required=True, help="the object to grasp")
    src = re.add_mutually_exclusive_group(required=True)
    src.add_argument(
        "--input", default=None, help="replay this input file (JSON lines of timed keys), headless"
    )
    src.add_argument(
        "--gui", action="store_true", help="drive the hand with the keyboard in the PyBullet GUI"
    )
    src.add_argument(
        "--freedrive",
        action="store_true",
        help="on the real UR5: guide the arm by hand (teach mode) with the bench file's drivers"
        " (e.g. --cell config/cells/ssg_ur5_primitives_real.yaml); keys c close, y held, n fell, q give up",
    )
    re.add_argument("--save-input", default=None, help="with --gui: write the keys pressed to this file")
    re.add_argument(
        "--keys", default=None, help="with --freedrive: take the keys from this file, not the terminal"
    )
    re.add_argument(
        "--operator", default="operator", help="with --freedrive: who demonstrates (default: %(default)s)"
    )
    re.add_argument(
        "--rate-hz",
        type=int,
        default=125,
        help="with --freedrive: frames per second recorded (default: %(default)s)",
    )
    re.add_argument("--out", default="runs/primitives/teleop", help="dataset folder (default: %(default)s)")
    re.add_argument("--seed", type=int, default=0, help="placement and sensor noise (default: %(default)s)")
    re.add_argument("--json", action="store_true", help="print the episode's summary as one JSON object")
    re.set_defaults(func=record_command)
    pr = sub.add_parser("primitives", help="grasp primitives learned from demonstrations (thesis ch. 4)")
    pw = pr.add_subparsers(dest="primitives_what", required=True)
    fi = pw.add_parser("fit", help="fit the bounding-box and shape models, trajectories and the shape CNN")
    fi.add_argument("dataset", help="a demonstrations dataset folder (scoopcell demos generate)")
    fi.add_argument("--out", default="runs/primitives/models", help="model folder (default: %(default)s)")
    fi.add_argument("--seed", type=int, default=0, help="(default: %(default)s)")
    fi.add_argument(
        "--epochs", type=int, default=25, help="shape CNN epochs; 0: no CNN (default: %(default)s)"
    )
    fi.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    fi.set_defaults(func=fit_command)


def _print(summary: dict[str, object], as_json: bool) -> None:
    if as_json:
        print(json.dumps(summary))
    else:
        for k, v in summary.items():
            print(f"{k}: {v}")


def generate_command(args: argparse.Namespace) -> int:
    """``demos generate``."""
    from scoopcell.app.campaigns.engine import default_workers
    from scoopcell.app.cli.primitives_demos import generate_demos

    config = find_config(Path(args.config))
    if args.workers is not None and args.workers < 1:
        print("scoopcell: --workers must be at least 1", file=sys.stderr)
        return EXIT_BAD_INPUT
    summary = generate_demos(config, Path(args.out), args.workers or default_workers(), args.ray)
    _print(summary, args.json)
    return EXIT_OK


def record_command(args: argparse.Namespace) -> int:
    """``demos record``."""
    from scoopcell.app.cli.primitives_teleop import record_teleop
    from scoopcell.app.config.objects import load_object_set, pick_objects
    from scoopcell.app.primitives.teleop import FileKeys

    if args.freedrive:
        return freedrive_command(args)
    objects = find_config(Path(args.objects))
    pick_objects(load_object_set(objects), [args.object], "--object")  # ConfigError naming the known ones
    if args.input is not None:
        try:
            list(FileKeys(Path(args.input)).presses())
        except (OSError, ValueError) as e:
            print(f"scoopcell: --input: {e}", file=sys.stderr)
            return EXIT_BAD_INPUT
    summary = record_teleop(
        find_config(Path(args.cell)),
        objects,
        args.object,
        Path(args.out),
        None if args.input is None else Path(args.input),
        args.seed,
        None if args.save_input is None else Path(args.save_input),
    )
    _print(summary, args.json)
    return EXIT_OK if summary.get("held") else 1


def freedrive_command(args: argparse.Namespace) -> int:
    """``demos record --freedrive``: the object need not be in the objects file (its shape
    class is taken from there when it is)."""
    from scoopcell.app.cli.primitives_freedrive import record_freedrive
    from scoopcell.app.config.objects import load_object_set
    from scoopcell.app.primitives.freedrive import FREEDRIVE_KEYS, FreedriveAborted, FreedriveSettings
    from scoopcell.app.primitives.teleop import FileKeys
    from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
    from scoopcell.app.services.device_process import NoSuchBackend
    from scoopcell.devices.errors import DeviceError

    known = load_object_set(find_config(Path(args.objects)))
    shape_class = known[args.object].shape_class if args.object in known else None
    if args.rate_hz < 1 or args.rate_hz > 500:
        print("scoopcell: --rate-hz must be within 1..500 (the controller's rate)", file=sys.stderr)
        return EXIT_BAD_INPUT
    if args.keys is not None:
        try:
            list(FileKeys(Path(args.keys), FREEDRIVE_KEYS).presses())
        except (OSError, ValueError) as e:
            print(f"scoopcell: --keys: {e}", file=sys.stderr)
            return EXIT_BAD_INPUT
    try:
        summary = record_freedrive(
            load_ssg_cell(find_config(Path(args.cell))),
            args.object,
            shape_class,
            Path(args.out),
            None if args.keys is None else Path(args.keys),
            FreedriveSettings(rate_hz=args.rate_hz, operator=args.operator),
        )
    except NoSuchBackend as e:
        print(f"scoopcell: {e}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except (DeviceError, FreedriveAborted, ValueError) as e:
        print(f"scoopcell: {e}", file=sys.stderr)
        return 1
    _print(summary, args.json)
    return EXIT_OK if summary.get("held") else 1


def fit_command(args: argparse.Namespace) -> int:
    """``primitives fit``."""
    from scoopcell.app.primitives.dataset import read_dataset
    from scoopcell.app.primitives.fit import fit_command_body

    dataset = Path(args.dataset)
    if not (dataset / "meta" / "episodes.jsonl").is_file():
        print(f"scoopcell: {dataset}: not a demonstrations dataset (no meta/episodes.jsonl)", file=sys.stderr)
        return EXIT_BAD_INPUT
    summary = fit_command_body(dataset, Path(args.out), args.seed)
    if args.epochs > 0:
        from scoopcell.app.primitives.shape_cnn import train_shape_cnn

        eps = [e for e in read_dataset(dataset) if e.held and e.shape_class and len(e.cloud_world_m) >= 20]
        cnn = train_shape_cnn(
            [e.cloud_world_m for e in eps],
            [str(e.shape_class) for e in eps],
            Path(args.out),
            args.epochs,
            seed=args.seed,
        )
        summary["shape_cnn_held_out_accuracy"] = cnn["held_out_accuracy"]
    _print(summary, args.json)
    return EXIT_OK
