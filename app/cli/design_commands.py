"""The ``design`` commands' bodies (imported when one runs: the topology stages, the scoop design,
torch for the selection CNN): ``design topology`` (thesis ch. 7), ``design scoops``,
``design train-select`` and ``design select`` (ch. 6). Their parser is ``app/cli/design.py``."""

from __future__ import annotations

import argparse
import json
import tempfile
from dataclasses import replace
from pathlib import Path
from typing import Any

from scoopcell.app.campaigns.engine import default_workers
from scoopcell.app.cli.common import EXIT_BAD_INPUT, EXIT_FAILED, EXIT_OK, to_stderr
from scoopcell.app.config.kinds import find_config
from scoopcell.app.config.loading import ConfigError
from scoopcell.app.config.objects import load_object_set, pick_objects
from scoopcell.app.scoop_design.design_scoops import ScoopDesignPlan, design_scoops
from scoopcell.app.scoop_design.selection import (
    SelectionDataError,
    choose_scoop,
    load_selection,
    predicted_success,
    selection_scoop_params,
    train_selection,
)
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.app.scoop_grasp.force_campaign import ForceCampaignPlan, run_force_campaign
from scoopcell.app.topology.config import TopologyConfig, load_topology_config
from scoopcell.app.topology.pipeline import design_topology
from scoopcell.planners.grippers.scoop_part import ScoopParams
from scoopcell.planners.learning.train_settings import TrainSettings
from scoopcell.planners.objects import ObjectsFileError
from scoopcell.planners.topology.scoop_plate import ScoopPlate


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
        parts = {s: ScoopParams.of(v) for s, v in selection_scoop_params(model_dir).items() if s in scoops}
        plannable = capture_scene_grid(spec, parts)
        predicted = predicted_success(model, scoops, load_voxels(grid))
    best = choose_scoop(predicted, plannable)
    result = {
        "hand": args.hand,
        "object": args.object,
        "predicted": predicted,
        "plannable": plannable,
        "choice": best,
    }
    print(
        json.dumps(result)
        if args.json
        else "\n".join(
            f"{s}: {p:.2f}" + ("" if plannable.get(s, True) else " (no feasible pose)")
            for s, p in predicted.items()
        )
        + f"\nchoice: {best}"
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
