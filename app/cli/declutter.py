"""``scoopcell declutter`` (thesis ch. 5): ``train`` a heightmap Q-policy in simulation,
``eval`` it on the test cases (Table 5.2), ``play`` one run to watch (``--gui``), ``make-case``
a test-case file from a seeded drop. The bodies are imported when a command runs (torch only
then)."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from scoopcell.app.cli.common import EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OK, Subparsers


def register(sub: Subparsers) -> None:
    """Add ``declutter`` to the command line."""
    de = sub.add_parser("declutter", help="decluttering with a learned heightmap policy (thesis ch. 5)")
    what = de.add_subparsers(dest="declutter_what", required=True)
    tr = what.add_parser("train", help="train a policy in simulation (checkpoints, resume)")
    tr.add_argument("config", help="training file, e.g. config/declutter/train_ssg_grasp_only.yaml")
    tr.add_argument("--out", required=True, help="model folder, e.g. models/declutter/ssg_grasp_only")
    tr.add_argument("--resume", action="store_true", help="continue the checkpoint in --out")
    tr.add_argument("--transitions", type=int, default=None, help="train to this many (default: the file's)")
    tr.add_argument("--workers", type=int, default=None, help="rollout processes (default: the file's)")
    tr.add_argument(
        "--ray",
        default=None,
        metavar="ADDRESS",
        help="the rollout workers as Ray actors on a cluster ('local': a private one on this machine)",
    )
    tr.add_argument("--no-progress", action="store_true", help="no progress bar")
    tr.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    tr.set_defaults(func=train_command)
    ev = what.add_parser("eval", help="a policy on the test cases (thesis Table 5.2)")
    ev.add_argument("config", help="evaluation file, e.g. config/trials/declutter_table_5_2.yaml")
    ev.add_argument("--policy", required=True, help="a model.pt (or its folder)")
    ev.add_argument(
        "--out", default=None, help="results folder (default: runs/declutter/eval/<policy folder>)"
    )
    ev.add_argument("--runs", type=int, default=None, help="runs per scene (default: the file's)")
    ev.add_argument("--workers", type=int, default=None, help="worker processes (default: the file's)")
    ev.add_argument("--json", action="store_true", help="print the results as one JSON object")
    ev.set_defaults(func=eval_command)
    pl = what.add_parser("play", help="one greedy run of a policy on a test case")
    pl.add_argument("--policy", required=True, help="a model.pt (or its folder)")
    pl.add_argument(
        "--case", required=True, help="a test-case file, e.g. config/declutter/test_cases/test-01-novel.txt"
    )
    pl.add_argument(
        "--objects", default="config/objects/table_5_1.yaml", help="objects file (default: %(default)s)"
    )
    pl.add_argument("--cell", default=None, help="cell file (default: the policy's training cell)")
    pl.add_argument("--gui", action="store_true", help="watch in the PyBullet GUI")
    pl.add_argument("--max-actions", type=int, default=30, help="(default: %(default)s)")
    pl.add_argument("--seed", type=int, default=0, help="(default: %(default)s)")
    pl.add_argument("--json", action="store_true", help="print each action as a JSON line")
    pl.set_defaults(func=play_command)
    cu = what.add_parser(
        "curves", help="training runs' learning curves in one figure (thesis Fig. 5.5's layout)"
    )
    cu.add_argument("runs", nargs="+", help="training output folders (each with its transitions.jsonl)")
    cu.add_argument("--out", required=True, help="the PNG to write")
    cu.set_defaults(func=curves_command)
    mc = what.add_parser("make-case", help="a test-case file from a seeded drop of named objects")
    mc.add_argument("--cell", default="config/cells/ssg_iiwa_declutter.yaml", help="(default: %(default)s)")
    mc.add_argument("--objects", default="config/objects/table_5_1.yaml", help="(default: %(default)s)")
    mc.add_argument("--names", required=True, help="comma-separated object names")
    mc.add_argument(
        "--area",
        type=float,
        default=0.6,
        help="fraction of the workspace's side dropped on (default: %(default)s)",
    )
    mc.add_argument("--seed", type=int, default=0, help="(default: %(default)s)")
    mc.add_argument("--out", required=True, help="the test-case file to write")
    mc.set_defaults(func=make_case_command)


def _policy_path(p: str) -> Path:
    path = Path(p)
    return path / "model.pt" if path.is_dir() else path


def _bad(msg: str) -> int:
    print(f"scoopcell: {msg}", file=sys.stderr)
    return EXIT_BAD_INPUT


def train_command(args: argparse.Namespace) -> int:
    """``declutter train``."""
    from scoopcell.app.declutter.config import load_train_config
    from scoopcell.app.declutter.train import train

    cfg = load_train_config(Path(args.config))
    update = {
        k: v for k, v in (("transitions", args.transitions), ("workers", args.workers)) if v is not None
    }
    if any(v < 1 for v in update.values()):
        return _bad("--transitions and --workers must be at least 1")
    cfg = cfg.model_copy(update=update)
    try:
        s = train(
            cfg, Path(args.out), resume=args.resume, progress=not args.no_progress, ray_address=args.ray
        )
    except FileExistsError as e:
        return _bad(str(e))
    summary = {
        "transitions": s.transitions,
        "final_grasp_success": s.final_grasp_success,
        "wall_s": round(s.wall_s, 1),
        "out": str(s.out),
    }
    print(json.dumps(summary) if args.json else "\n".join(f"{k}: {v}" for k, v in summary.items()))
    return EXIT_OK


def eval_command(args: argparse.Namespace) -> int:
    """``declutter eval``."""
    from scoopcell.app.declutter.config import load_eval_config
    from scoopcell.app.declutter.evaluate import evaluate
    from scoopcell.app.declutter.scenes import TestCaseError

    cfg = load_eval_config(Path(args.config))
    update = {k: v for k, v in (("runs_per_scene", args.runs), ("workers", args.workers)) if v is not None}
    if any(v < 1 for v in update.values()):
        return _bad("--runs and --workers must be at least 1")
    cfg = cfg.model_copy(update=update)
    policy = _policy_path(args.policy)
    if not policy.is_file():
        return _bad(f"{policy}: no such policy file")
    out = Path(args.out) if args.out else Path("runs/declutter/eval") / policy.parent.name
    try:
        summary = evaluate(cfg, policy, out, progress=not args.json)
    except (TestCaseError, ValueError) as e:
        return _bad(str(e))
    if args.json:
        print(json.dumps(summary))
    else:
        print((out / "results.md").read_text())
    return EXIT_OK


def play_command(args: argparse.Namespace) -> int:
    """``declutter play``."""
    from dataclasses import asdict

    from scoopcell.app.config.kinds import find_config
    from scoopcell.app.config.objects import load_object_set
    from scoopcell.app.declutter.config import load_cell
    from scoopcell.app.declutter.policy import QPolicy, load_model
    from scoopcell.app.declutter.scenes import TestCaseError, read_test_case
    from scoopcell.app.declutter.session import DeclutterSession

    policy_path = _policy_path(args.policy)
    try:
        net, train_cfg = load_model(policy_path)
        objects = load_object_set(find_config(Path(args.objects)))
        case = read_test_case(find_config(Path(args.case)), set(objects))
    except (TestCaseError, ValueError, OSError) as e:
        return _bad(str(e))
    cell = load_cell(Path(args.cell) if args.cell else find_config(Path(train_cfg["cell"])))
    session = DeclutterSession(cell, objects, seed=args.seed, gui=args.gui)
    try:
        session.place_scene(case)
        total, grasped, policy = session.objects_left, 0, QPolicy(net, session.reach)
        hm = session.observe()
        for k in range(args.max_actions):
            if not session.objects_left:
                break
            d = policy.choose(hm)
            before = hm
            r, hm = session.execute(d.action, before)
            if not r.motor_success:  # futile if the scene is also unchanged (the policy checks)
                policy.note_futile(d.action, before)
            grasped += int(r.grasped is not None)
            row = {
                "step": k + 1,
                **asdict(r.action),
                "q": round(d.q_value, 3),
                "reward": r.reward,
                "grasped": r.grasped,
                "motor": r.motor_success,
                "physics": r.physics_success,
                "left": session.objects_left,
            }
            print(json.dumps(row) if args.json else " ".join(f"{a}={b}" for a, b in row.items()), flush=True)
    finally:
        session.close()
    print(f"grasped {grasped} of {total} objects")
    return EXIT_OK if session.objects_left == 0 else EXIT_FAILED


def make_case_command(args: argparse.Namespace) -> int:
    """``declutter make-case``."""
    import numpy as np

    from scoopcell.app.config.kinds import find_config
    from scoopcell.app.config.objects import load_object_set
    from scoopcell.app.declutter.config import load_cell
    from scoopcell.app.declutter.scenes import write_test_case
    from scoopcell.app.declutter.session import DeclutterSession

    objects = load_object_set(find_config(Path(args.objects)))
    names = [n.strip() for n in args.names.split(",") if n.strip()]
    unknown = [n for n in names if n not in objects]
    if unknown or not names:
        return _bad(f"--names: unknown objects {unknown}" if unknown else "--names: none given")
    if not 0.1 <= args.area <= 1.0:
        return _bad("--area must be in 0.1..1")
    session = DeclutterSession(load_cell(Path(args.cell)), objects, seed=args.seed)
    try:
        session.drop_scene(
            [objects[n] for n in names], np.random.default_rng(args.seed), area_fraction=args.area
        )
        entries = session.scene_entries()
    finally:
        session.close()
    write_test_case(
        Path(args.out),
        entries,
        f"dropped with seed {args.seed} over {args.area:.0%} of the workspace: {', '.join(names)}\n(scoopcell declutter make-case)",
    )
    print(f"{args.out}: {len(entries)} of {len(names)} objects on the table")
    return EXIT_OK if entries else EXIT_FAILED


def curves_command(args: argparse.Namespace) -> int:
    """``declutter curves``."""
    from scoopcell.app.declutter.figures import learning_curve, plot_learning_curve

    curves = {}
    for d in map(Path, args.runs):
        log = d / "transitions.jsonl"
        if not log.is_file():
            return _bad(f"{d}: no transitions.jsonl (not a training folder)")
        rows = [json.loads(x) for x in log.read_text().splitlines() if x.strip()]
        curves[d.name] = learning_curve(rows)
    plot_learning_curve(curves, Path(args.out))
    for name, c in curves.items():
        last = c["grasp_success"][-1] if c["grasp_success"] else None
        print(f"{name}: {len(c['step'])} grasps, final grasp success {last}")
    return EXIT_OK
