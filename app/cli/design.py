"""``scoopcell design topology CONFIG``: the data-driven topology optimisation of the SSG's scoop
(thesis ch. 7) - the force-sensed grasp campaign (the scoop-grasp system's), the force-map
analysis, SIMP and the STL (the topology system's), each stage cached in the output folder and
resumed when run again."""

from __future__ import annotations

import argparse
import json
import tempfile
from dataclasses import replace
from pathlib import Path
from typing import Any

from scoopcell.app.campaigns.engine import default_workers
from scoopcell.app.cli.common import EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OK, Subparsers, to_stderr
from scoopcell.app.config.kinds import find_config
from scoopcell.app.config.loading import ConfigError
from scoopcell.app.config.objects import load_object_set, pick_objects
from scoopcell.app.scoop_design.design_scoops import HANDS, ScoopDesignPlan, design_scoops
from scoopcell.app.scoop_design.selection import (
    SelectionDataError,
    load_selection,
    predicted_success,
    train_selection,
)
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.app.scoop_grasp.force_campaign import ForceCampaignPlan, run_force_campaign
from scoopcell.app.topology.config import TopologyConfig, load_topology_config
from scoopcell.app.topology.pipeline import design_topology
from scoopcell.planners.learning.voxel_cnn import TrainSettings
from scoopcell.planners.objects import ObjectsFileError
from scoopcell.planners.topology.scoop_plate import ScoopPlate


def register(sub: Subparsers) -> None:
    """Add ``design`` to the command line."""
    de = sub.add_parser(
        "design", help="design gripper parts: scoops for a hand (ch. 6), the scoop's topology (ch. 7)"
    )
    what = de.add_subparsers(dest="design_what", required=True)
    topo = what.add_parser("topology", help="force campaign -> analysis -> SIMP -> STL of the scoop")
    topo.add_argument("config", help="topology design file, e.g. config/design/topology_ssg.yaml")
    topo.add_argument("--out", default=None, help="output folder (default runs/design/<config name>)")
    topo.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    topo.add_argument("--ray", default=None, metavar="ADDRESS", help="run the campaign on a Ray cluster")
    topo.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    topo.add_argument("--quiet", action="store_true", help="no progress lines")
    topo.set_defaults(func=design_topology_command)
    sc = what.add_parser("scoops", help="optimal scoops over object-wall pairs, clustered (thesis ch. 6)")
    sc.add_argument("--hand", choices=HANDS, required=True, help="the hand the scoops are for")
    sc.add_argument(
        "--objects", default="config/objects/ycb_like.yaml", help="objects file (default: %(default)s)"
    )
    sc.add_argument("--object", action="append", default=None, help="only this object (repeatable)")
    sc.add_argument("--walls", type=int, default=6, help="random wall yaws per object (default: %(default)s)")
    sc.add_argument("--seed", type=int, default=6001, help="walls and GA seeds (default: %(default)s)")
    sc.add_argument("--out", default=None, help="output folder (default runs/design/scoops_<hand>)")
    sc.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    sc.add_argument("--ray", default=None, metavar="ADDRESS", help="run the pairs on a Ray cluster")
    sc.add_argument("--json", action="store_true", help="print the scoops and timings as one JSON object")
    sc.add_argument("--quiet", action="store_true", help="no progress lines")
    sc.set_defaults(func=design_scoops_command)
    tr = what.add_parser("train-select", help="train the scoop-selection CNN on a labelling campaign (ch. 6)")
    tr.add_argument("--hand", choices=HANDS, default="ssg", help="the hand (default: %(default)s)")
    tr.add_argument(
        "--labels",
        default="runs/trials/scoop_design_labels",
        help="a 'selection: every' scoop-design campaign's folder (default: %(default)s)",
    )
    tr.add_argument("--out", default=None, help="checkpoint folder (default runs/design/select_<hand>)")
    tr.add_argument("--epochs", type=int, default=TrainSettings.epochs, help="(default: %(default)s)")
    tr.add_argument("--seed", type=int, default=0, help="(default: %(default)s)")
    tr.add_argument("--json", action="store_true", help="print the training summary as one JSON object")
    tr.set_defaults(func=train_select_command)
    se = what.add_parser("select", help="the CNN's predicted success of each scoop for an object at a wall")
    se.add_argument("--hand", choices=HANDS, default="ssg", help="the hand (default: %(default)s)")
    se.add_argument("--object", required=True, help="an object of the objects file")
    se.add_argument(
        "--objects",
        default="config/objects/scoop_design_test.yaml",
        help="objects file (default: %(default)s)",
    )
    se.add_argument("--cell", default="config/cells/ssg_iiwa.yaml", help="bench file (default: %(default)s)")
    se.add_argument(
        "--yaw", type=float, default=0.0, help="the object's yaw at the wall, rad (default: %(default)s)"
    )
    se.add_argument("--model", default=None, help="checkpoint folder (default runs/design/select_<hand>)")
    se.add_argument("--seed", type=int, default=0, help="(default: %(default)s)")
    se.add_argument("--json", action="store_true", help="print the predictions as one JSON object")
    se.set_defaults(func=select_command)


def force_plan(cfg: TopologyConfig, cell: Path, objects: Path, names: list[str]) -> ForceCampaignPlan:
    """The scoop-grasp force campaign a topology design file asks for."""
    return ForceCampaignPlan(
        cell_path=str(cell),
        objects_path=str(objects),
        objects=tuple(names),
        orientations=cfg.orientations,
        seed=cfg.seed,
        grid_rows=cfg.sensing.grid_rows,
        grid_cols=cfg.sensing.grid_cols,
        sample_period_s=1.0 / cfg.sensing.sample_hz,
        judge_after_s=cfg.sensing.judge_after_s,
        object_friction=cfg.object_friction,
        xy_jitter_m=cfg.xy_jitter_m,
    )


def _plate(cell: Path, cfg: TopologyConfig) -> ScoopPlate:
    gripper = load_ssg_cell(cell).gripper
    return ScoopPlate(
        width_m=gripper.scoop_width_m,
        length_m=gripper.scoop_length_m,
        thickness_m=gripper.scoop_thickness_m,
        element_size_m=cfg.simp.element_size_m,
        keep_tip_m=gripper.scoop_wedge_length_m,
    )


def _stage(
    plan: ForceCampaignPlan, out: Path, cfg: TopologyConfig, plate: ScoopPlate, args: argparse.Namespace
) -> dict[str, Any]:
    """One round: the force campaign into out/campaign, then analysis, SIMP and STL into out."""
    results = run_force_campaign(
        plan, out / "campaign", args.workers or default_workers(), quiet=args.quiet, ray_address=args.ray
    )
    if not args.quiet:
        to_stderr(
            f"{out}: campaign {sum(r.success for r in results)}/{len(results)} grasps held (support rule)"
        )
    summary = design_topology(out / "campaign", out, cfg, plate, quiet=args.quiet or args.json)
    if not args.json:
        to_stderr(
            f"{out}: SIMP compliance {summary['simp']['compliance_j']:.4g} J in {summary['simp']['iterations']} "
            f"iterations; STL {summary['stl']['path']} ({summary['stl']['volume_m3'] * 1e6:.2f} cm³ of "
            f"{summary['stl']['plate_volume_m3'] * 1e6:.2f})"
        )
    return summary


def design_scoops_command(args: argparse.Namespace) -> int:
    """Optimise the pairs (resuming), cluster them, and print the scoops."""
    if args.walls < 1 or (args.workers is not None and args.workers < 1):
        to_stderr("design scoops: --walls and --workers must be at least 1")
        return EXIT_BAD_INPUT
    objects_path = find_config(Path(args.objects))
    try:
        objects = load_object_set(objects_path)
        names = pick_objects(objects, args.object, str(objects_path))
    except (ConfigError, ObjectsFileError, ValueError) as e:
        to_stderr(f"design scoops: {e}")
        return EXIT_BAD_INPUT
    plan = ScoopDesignPlan(args.hand, str(objects_path), tuple(names), args.walls, args.seed)
    out = Path(args.out) if args.out else Path("runs") / "design" / f"scoops_{args.hand}"
    summary = design_scoops(plan, out, args.workers or default_workers(), args.quiet or args.json, args.ray)
    if args.json:
        print(json.dumps(summary))
    else:
        print((out / "table_6_1.md").read_text(encoding="utf-8"))
    return EXIT_OK


def train_select_command(args: argparse.Namespace) -> int:
    """Train the selection CNN (seeded) and write its checkpoint, config and curve."""
    if args.epochs < 1:
        to_stderr("design train-select: --epochs must be at least 1")
        return EXIT_BAD_INPUT
    out = Path(args.out) if args.out else Path("runs") / "design" / f"select_{args.hand}"
    try:
        summary = train_selection(
            Path(args.labels), out, args.hand, TrainSettings(epochs=args.epochs, seed=args.seed)
        )
    except SelectionDataError as e:
        to_stderr(f"design train-select: {e}")
        return EXIT_BAD_INPUT
    print(
        json.dumps(summary)
        if args.json
        else f"{out}: {summary['samples']} grids, loss {summary['train_loss']} (held out {summary['val_loss']})"
    )
    return EXIT_OK


def select_command(args: argparse.Namespace) -> int:
    """Place the object against the bench's wall, capture the scene's grid, print each scoop's
    predicted success."""
    from scoopcell.app.cli.scoop_design_trials import ORIGINAL, capture_scene_grid
    from scoopcell.app.runs.voxel_files import load_voxels
    from scoopcell.app.scoop_grasp.trials import SsgTrialSpec

    model_dir = Path(args.model) if args.model else Path("runs") / "design" / f"select_{args.hand}"
    objects_path = find_config(Path(args.objects))
    cell_path = find_config(Path(args.cell))
    try:
        model, scoops = load_selection(model_dir)
        objects = load_object_set(objects_path)
        pick_objects(objects, [args.object], str(objects_path))
        bench = load_ssg_cell(cell_path)
    except (SelectionDataError, ConfigError, ObjectsFileError) as e:
        to_stderr(f"design select: {e}")
        return EXIT_BAD_INPUT
    with tempfile.TemporaryDirectory() as tmp:
        grid = Path(tmp) / "scene.npy"
        spec = SsgTrialSpec(
            0,
            args.object,
            "select",
            "against_wall",
            "wall",
            "f_o2",
            args.seed,
            bench.object_area_xy_m,
            args.yaw,
            str(cell_path.resolve()),
            0.5,
            str(objects_path.resolve()),
            scoop=ORIGINAL,
            voxels_path=str(grid),
        )
        capture_scene_grid(spec)
        predicted = predicted_success(model, scoops, load_voxels(grid))
    best = max(predicted, key=lambda s: predicted[s])
    result = {"hand": args.hand, "object": args.object, "predicted": predicted, "choice": best}
    print(
        json.dumps(result)
        if args.json
        else "\n".join(f"{s}: {p:.2f}" for s, p in predicted.items()) + f"\nchoice: {best}"
    )
    return EXIT_OK


def design_topology_command(args: argparse.Namespace) -> int:
    """Run (or resume) every stage, then the loop's iterations, and print the summary."""
    path = Path(args.config)
    cfg, cell, objects, names = load_topology_config(path)
    out = Path(args.out) if args.out else Path("runs") / "design" / path.stem
    plate = _plate(cell, cfg)
    plan = force_plan(cfg, cell, objects, names)
    try:
        summary = _stage(plan, out, cfg, plate, args)
        rounds = []
        previous = out
        for k in range(1, cfg.loop.iterations + 1):
            # the loop closed: the last optimal scoop mounted, its grasps re-run and re-analysed
            loop_plan = replace(
                plan,
                objects=tuple(cfg.loop.objects or names),
                orientations=cfg.loop.orientations or cfg.orientations,
                scoop_design_file=str((previous / "scoop_optimal.json").resolve()),
                scoop=f"iteration_{k}",
            )
            previous = out / f"iteration_{k}"
            it = _stage(loop_plan, previous, cfg, plate, args)
            rounds.append({"iteration": k, "campaign": it["campaign"], "simp": it["simp"], "stl": it["stl"]})
    except ValueError as e:
        to_stderr(f"design topology: {e}")
        return EXIT_FAILED
    summary["loop"] = rounds
    (out / "summary.json").write_text(json.dumps(summary, indent=1))
    if args.json:
        print(json.dumps(summary))
    return EXIT_OK
