"""Thesis ch. 6.3 in simulation (``kind: scoop_design`` trials files): the scoop grasp of ch. 3
sliding down a wall beside the object (the "box that constrains the object"), with a designed
scoop mounted on the SSG in place of its own.

- ``selection: every`` — every scoop (the original and those ``scoopcell design scoops``
  wrote) on every object, at the same seeded placements: the CNN's labels (each trial's voxel
  grid saved) and the layout of Table 6.2 (Experiment 1).
- ``selection: cnn`` — the original scoop and the one the trained CNN picks from the scene's
  voxel grid, per trial (Experiment 2): ``--json`` prints ``{"optimal": {"success", "trials"},
  "original": {...}, "per_object": ...}``.

It lives in the composition root because it joins two systems: the scoop-grasp system runs the
grasps, the scoop-design system's scoops and CNN choose what is mounted.
"""

from __future__ import annotations

import json
import math
import time
import traceback
from collections.abc import Mapping
from dataclasses import asdict, dataclass, replace
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from scoopcell.app.campaigns.engine import Campaign, CampaignOptions, with_object_options, with_options
from scoopcell.app.cli.softhand_trials import (
    SoftHandLoaded,
    SoftHandTrialSpec,
    describe_softhand,
    load_softhand,
    plan_softhand,
    run_softhand_trial,
    summarise_softhand,
    write_softhand_outputs,
)
from scoopcell.app.config.loading import ConfigError, read_yaml, validate
from scoopcell.app.config.objects import load_object_set
from scoopcell.app.scoop_design.selection import (
    SelectionDataError,
    choose_scoop,
    load_selection,
    predicted_success,
    selection_scoop_params,
)
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.app.scoop_grasp.trials import SsgTrialResult, SsgTrialSpec, run_ssg_trial
from scoopcell.planners.grippers.scoop_part import ScoopParams
from scoopcell.planners.specs import StrictModel

ORIGINAL = "OS"
# Fig. 6.9a: the thesis's Experiment 2 overall, original against the CNN's scoop
THESIS_EXP2 = {"original": 0.45, "optimal": 0.80}


class ScoopDesignTrialsConfig(StrictModel):
    """A ch. 6 trials file."""

    kind: Literal["scoop_design"]
    cell: str  # relative to the file
    objects_file: str  # relative to the file
    objects: list[str] | None = None
    scoops_file: str = "runs/design/scoops_ssg/scoops.json"  # from the working directory
    scoops: list[str] | None = None  # of the scoops file, and OS; all of them when absent
    selection: Literal["every", "cnn"] = "every"
    model_dir: str = "runs/design/select_ssg"  # the CNN (selection: cnn), from the working directory
    plane: Literal["wall", "table"] = "wall"
    trials_per_condition: Annotated[int, Field(ge=1, le=100)] = 10  # per object and scoop
    seed: int = 0
    xy_jitter_m: Annotated[float, Field(ge=0.0, le=0.1)] = 0.02
    object_friction: Annotated[float, Field(ge=0.0, le=2.0)] = 0.5
    voxels_dir: str | None = None  # default runs/trials/<file name>/voxels
    # selection: every — also give the CNN's estimate per object and scoop (Table 6.2's layout)
    compare_cnn: bool = False


def _part(p: ScoopParams) -> tuple[float, float, float, float, float]:
    return (p.dx_m, p.dy_m, p.length_m, p.width_m, p.yaw_rad)


def load_scoops(path: Path) -> dict[str, ScoopParams]:
    """The original scoop and the designed ones of a ``design scoops`` output, by label."""
    data = json.loads(path.read_text(encoding="utf-8"))
    scoops = {ORIGINAL: ScoopParams.from_mm_deg(data["original"])} if data.get("original") else {}
    scoops.update({row["scoop"]: ScoopParams.from_mm_deg(row) for row in data["scoops"]})
    return scoops


@dataclass(frozen=True)
class Loaded:
    """The checked file, its folder and the scoops it runs."""

    cfg: ScoopDesignTrialsConfig
    path: Path
    scoops: dict[str, ScoopParams]


def load(path: Path, options: CampaignOptions) -> Loaded | SoftHandLoaded:
    """The checked file (with the command line's options) and its scoops; a file with
    ``hand: softhand`` is the SoftHand's (``softhand_trials``)."""
    data = read_yaml(path)
    if isinstance(data, dict) and data.get("hand") == "softhand":
        return load_softhand(path, options)
    if options.items:
        raise ConfigError(f"{path}: --items does not apply to scoop-design trials")
    cfg = with_options(validate(ScoopDesignTrialsConfig, data, path), options)
    cfg = with_object_options(cfg, path, options)
    if not Path(cfg.scoops_file).exists():
        raise ConfigError(
            f"{path}: field scoops_file: {cfg.scoops_file} is missing: run scoopcell design scoops first"
        )
    scoops = load_scoops(Path(cfg.scoops_file))
    if ORIGINAL not in scoops:
        raise ConfigError(
            f"{path}: field scoops_file: {cfg.scoops_file} has no original scoop (a design for the SSG)"
        )
    unknown = [s for s in cfg.scoops or () if s not in scoops]
    if unknown:
        raise ConfigError(f"{path}: field scoops: unknown scoop {unknown[0]!r} (known: {', '.join(scoops)})")
    if cfg.scoops:
        scoops = {k: v for k, v in scoops.items() if k in cfg.scoops or k == ORIGINAL}
    if cfg.selection == "cnn" or cfg.compare_cnn:
        try:
            _, chosen_from = load_selection(Path(cfg.model_dir))
        except SelectionDataError as e:
            raise ConfigError(f"{path}: field model_dir: {e}") from None
        # the scoops as the CNN's labels measured them (a later design run may have moved them)
        trained = selection_scoop_params(Path(cfg.model_dir))
        scoops = {**scoops, **{k: ScoopParams.of(v) for k, v in trained.items() if k in chosen_from}}
        missing = [s for s in chosen_from if s not in scoops]
        if missing:
            raise ConfigError(
                f"{path}: field model_dir: the CNN's scoop {missing[0]!r} is not in {cfg.scoops_file}"
            )
    return Loaded(cfg, path, scoops)


@dataclass(frozen=True)
class ScoopDesignTrialSpec:
    """One trial: the scoop-grasp trial, and — for the CNN's condition — the CNN to ask."""

    index: int
    ssg: SsgTrialSpec
    condition: str  # a scoop's label (selection: every), or original / optimal (cnn)
    model_dir: str | None = None
    scoops: tuple[tuple[str, tuple[float, float, float, float, float]], ...] = ()
    record_path: str | None = None  # trials --record: this trial's rerun recording


@dataclass(frozen=True)
class ScoopDesignTrialResult:
    """What one trial gave (the scoop mounted, what the CNN predicted, the grasp's outcome)."""

    index: int
    object: str
    condition: str
    scoop: str
    success: bool
    outcome: str
    failed_in: str | None
    reason: str | None
    voxels_path: str | None
    predicted: str | None = None  # JSON {scoop: p}
    error: str | None = None
    plannable: str | None = None  # JSON {scoop: whether the planner found a pose with it}


def plan(loaded: Loaded, path: Path, per_condition: int | None) -> list[ScoopDesignTrialSpec]:
    """Every object × placement × scoop (``every``) or × {original, optimal} (``cnn``); the
    placements drawn once per object, so each scoop meets the same ones."""
    cfg = loaded.cfg
    cell_path = str((path.parent / cfg.cell).resolve())
    cx, cy = load_ssg_cell(Path(cell_path)).object_area_xy_m
    k = per_condition or cfg.trials_per_condition
    rng = np.random.default_rng(cfg.seed)
    # one folder per seed and count: the same placements (and grids) whenever both are the same
    vox = (
        Path(cfg.voxels_dir) if cfg.voxels_dir else Path("runs") / "trials" / path.stem / "voxels"
    ) / f"seed{cfg.seed}_k{k}"
    conditions = list(loaded.scoops) if cfg.selection == "every" else ["original", "optimal"]
    parts = tuple((s, _part(p)) for s, p in loaded.scoops.items())
    specs: list[ScoopDesignTrialSpec] = []
    for name in cfg.objects or ():
        offset = rng.uniform(0.0, math.pi / k)
        poses = [
            (
                tuple(
                    float(v) for v in np.array([cx, cy]) + rng.uniform(-cfg.xy_jitter_m, cfg.xy_jitter_m, 2)
                ),
                offset + t * math.pi / k,
                int(rng.integers(2**31)),
            )
            for t in range(k)
        ]
        for cond in conditions:
            for xy, yaw, seed in poses:
                i = len(specs)
                label = ORIGINAL if cond == "original" else cond
                base = SsgTrialSpec(
                    index=i,
                    object=name,
                    condition=cond,
                    placement="against_wall",
                    plane=cfg.plane,
                    objective="f_o2",
                    seed=seed,
                    xy_m=(xy[0], xy[1]),
                    yaw_rad=float(yaw),
                    cell_path=cell_path,
                    object_friction=cfg.object_friction,
                    objects_path=str((path.parent / cfg.objects_file).resolve()),
                    scoop=label if cond != "optimal" else None,
                    scoop_part=_part(loaded.scoops[label]) if cond != "optimal" else None,
                    voxels_path=str((vox / f"{i:04d}.npy").resolve()),
                )
                cnn = cond == "optimal"
                specs.append(
                    ScoopDesignTrialSpec(i, base, cond, cfg.model_dir if cnn else None, parts if cnn else ())
                )
    return specs


def _choose(spec: ScoopDesignTrialSpec) -> tuple[SsgTrialSpec, dict[str, float], dict[str, bool]]:
    """The scoop for this trial's scene: the scene built with the original scoop, its grid
    captured (the camera sees the object and the wall, not the hand) and each scoop's plan
    tried; the CNN's best among the plannable ones (``choose_scoop``)."""
    from scoopcell.app.runs.voxel_files import load_voxels

    probe = replace(spec.ssg, scoop=ORIGINAL, scoop_part=None)
    grid_path = Path(str(spec.ssg.voxels_path))
    plannable = capture_scene_grid(probe, {s: ScoopParams.of(p) for s, p in spec.scoops})
    model, scoops = load_selection(Path(str(spec.model_dir)))
    predicted = predicted_success(model, scoops, load_voxels(grid_path))
    best = choose_scoop(predicted, plannable)
    part = dict(spec.scoops)[best]
    return replace(spec.ssg, scoop=best, scoop_part=part), predicted, plannable


def capture_scene_grid(spec: SsgTrialSpec, parts: Mapping[str, ScoopParams] | None = None) -> dict[str, bool]:
    """Build the bench, place the object against the wall and save the scene's grid (where
    ``spec.voxels_path`` is set). With ``parts``, say for each scoop whether the scoop grasp's
    planner finds a feasible pre-grasp pose in that scene with it mounted (perception and the
    GA, seeded as the trial's grasp: nothing moves)."""
    from scoopcell.app.runs.voxel_files import save_voxels
    from scoopcell.app.scoop_grasp.run import against_wall_xy, bench_grasp_settings
    from scoopcell.app.scoop_grasp.scene_voxels import scene_voxels
    from scoopcell.behaviors.scoop_grasp.executor import ScoopGrasp
    from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell

    cell = load_ssg_cell(Path(spec.cell_path))
    sim = build_ssg_sim_cell(cell, seed=spec.seed)
    try:
        obj = load_object_set(spec.objects_path)[spec.object]
        xy = against_wall_xy(cell, obj, spec.xy_m, spec.yaw_rad)
        sim.world.place_object(obj, xy, spec.yaw_rad, lateral_friction=spec.object_friction)
        sim.world.advance(0.5)
        settings = bench_grasp_settings(
            cell, plane=spec.plane, objective=spec.objective, seed=spec.seed % 10_000
        )
        if spec.voxels_path is not None:
            save_voxels(Path(spec.voxels_path), scene_voxels(sim.camera, settings))
        plannable = {}
        for name, part in (parts or {}).items():
            geometry = cell.gripper.with_scoop_part(part).geometry()
            grasp = ScoopGrasp(sim.arm, sim.hand, sim.camera, geometry, settings, object_name=spec.object)
            states = grasp.handlers()
            plannable[name] = states["perceive"]()[0] == "succeeded" and states["plan"]()[0] == "succeeded"
        return plannable
    finally:
        sim.close()


def run_trial(spec: ScoopDesignTrialSpec) -> ScoopDesignTrialResult:
    """One trial in a worker: choose the scoop (the CNN's condition), then the grasp."""
    t0 = time.perf_counter()
    predicted: dict[str, float] | None = None
    plannable: dict[str, bool] | None = None
    try:
        ssg = spec.ssg
        if spec.model_dir is not None:
            ssg, predicted, plannable = _choose(spec)
        ssg = replace(ssg, record_path=spec.record_path)
        r: SsgTrialResult = run_ssg_trial(ssg)
        return ScoopDesignTrialResult(
            spec.index,
            r.object,
            spec.condition,
            str(ssg.scoop),
            r.success,
            r.outcome,
            r.failed_in,
            r.reason,
            ssg.voxels_path,
            json.dumps(predicted) if predicted else None,
            r.error,
            json.dumps(plannable) if plannable else None,
        )
    except Exception as e:  # a crashed trial is a failed trial, reported
        err = f"{type(e).__name__}: {e}\n{traceback.format_exc(limit=3)}"
        return ScoopDesignTrialResult(
            spec.index,
            spec.ssg.object,
            spec.condition,
            str(spec.ssg.scoop),
            False,
            "error",
            None,
            None,
            None,
            json.dumps(predicted) if predicted else None,
            f"{err} ({time.perf_counter() - t0:.1f} s)",
            json.dumps(plannable) if plannable else None,
        )


def summarise(results: list[ScoopDesignTrialResult], loaded: Loaded) -> dict[str, Any]:
    """Successes per condition and per object; for the CNN's campaign the Exp. 2 layout."""
    cfg = loaded.cfg

    def count(rs: list[ScoopDesignTrialResult]) -> dict[str, int]:
        return {"success": sum(r.success for r in rs), "trials": len(rs)}

    conditions = sorted({r.condition for r in results}, key=lambda c: (c != ORIGINAL and c != "original", c))
    out: dict[str, Any] = {c: count([r for r in results if r.condition == c]) for c in conditions}
    out["selection"] = cfg.selection
    out["scoops"] = list(loaded.scoops)
    out["scoop_params"] = {k: [round(float(v), 6) for v in p.vector()] for k, p in loaded.scoops.items()}
    out["per_object"] = {
        o: {c: count([r for r in results if r.condition == c and r.object == o]) for c in conditions}
        for o in cfg.objects or ()
    }
    if cfg.selection == "cnn":
        out["chosen"] = {
            o: sorted({r.scoop for r in results if r.object == o and r.condition == "optimal"})
            for o in cfg.objects or ()
        }
    if cfg.selection == "every" and cfg.compare_cnn:
        out["cnn"] = _cnn_estimates(results, Path(cfg.model_dir))
        out["cnn_choice_is_best"] = {
            o: max(est, key=lambda s: est[s]) in _best_measured(out["per_object"][o])
            for o, est in out["cnn"].items()
        }
    out["errors"] = [f"trial {r.index} ({r.object}): {r.error.splitlines()[0]}" for r in results if r.error]
    return out


def _best_measured(per_scoop: dict[str, dict[str, int]]) -> set[str]:
    """The scoops with the highest measured success rate (ties: all of them)."""
    rate = {s: c["success"] / max(c["trials"], 1) for s, c in per_scoop.items()}
    top = max(rate.values())
    return {s for s, r in rate.items() if r == top}


def _cnn_estimates(results: list[ScoopDesignTrialResult], model_dir: Path) -> dict[str, dict[str, float]]:
    """The CNN's mean estimate per object and scoop over the grids of that object's trials."""
    from scoopcell.app.runs.voxel_files import load_voxels

    model, scoops = load_selection(model_dir)
    grids: dict[str, list[np.ndarray]] = {}
    for r in results:
        if r.voxels_path and Path(r.voxels_path).exists():
            grids.setdefault(r.object, []).append(load_voxels(Path(r.voxels_path)))
    out = {}
    for o, gs in grids.items():
        est = [predicted_success(model, scoops, g) for g in gs]
        out[o] = {s: round(float(np.mean([e[s] for e in est])), 3) for s in scoops}
    return out


def write_outputs(
    out: Path, summary: dict[str, Any], results: list[ScoopDesignTrialResult], loaded: Loaded
) -> None:
    """results.json and results.md (per object and scoop; the thesis's Exp. 2 figure beside)."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(
        json.dumps({"summary": summary, "trials": [asdict(r) for r in results]}, indent=1)
    )
    conds = [c for c in summary if isinstance(summary[c], dict) and "success" in summary[c]]
    rows = ["| Object | " + " | ".join(conds) + " |", "|---|" + "---|" * len(conds)]
    for o, per in summary["per_object"].items():
        chosen = f" ({', '.join(summary['chosen'][o])})" if "chosen" in summary else ""
        rows.append(
            f"| {o}{chosen} | " + " | ".join(f"{per[c]['success']}/{per[c]['trials']}" for c in conds) + " |"
        )
    rows.append(
        "| **Total** | "
        + " | ".join(f"**{summary[c]['success']}/{summary[c]['trials']}**" for c in conds)
        + " |"
    )
    md = f"# Scoop grasps sliding down a wall, by scoop (thesis ch. 6.3; selection: {summary['selection']})\n\n"
    md += "\n".join(rows) + "\n"
    if "cnn" in summary:
        md += "\nThe CNN's estimate (mean over each object's grids), and whether its choice is the best measured scoop:\n\n"
        for o, est in summary["cnn"].items():
            md += f"- {o}: " + ", ".join(f"{s} {p:.2f}" for s, p in est.items())
            md += f" — {'best' if summary['cnn_choice_is_best'][o] else 'not the best'}\n"
    if summary["selection"] == "cnn":
        md += f"\nThesis, Experiment 2 (Fig. 6.9a): original {THESIS_EXP2['original']:.0%}, optimal (the CNN's) {THESIS_EXP2['optimal']:.0%}.\n"
    if summary["errors"]:
        md += "\nTrials that crashed:\n" + "\n".join(f"- {e}" for e in summary["errors"]) + "\n"
    (out / "results.md").write_text(md)


def describe(loaded: Loaded, n: int) -> str:
    """One line naming the campaign."""
    return f"scoop design ({loaded.cfg.selection}): {n} wall-slide grasps, scoops {', '.join(loaded.scoops)}"


def _plan_any(loaded: Loaded | SoftHandLoaded, path: Path, per_condition: int | None) -> list[Any]:
    if isinstance(loaded, SoftHandLoaded):
        return list(plan_softhand(loaded, path, per_condition))
    return list(plan(loaded, path, per_condition))


def _run_any(spec: ScoopDesignTrialSpec | SoftHandTrialSpec) -> Any:
    return run_softhand_trial(spec) if isinstance(spec, SoftHandTrialSpec) else run_trial(spec)


def _summarise_any(results: list[Any], loaded: Loaded | SoftHandLoaded) -> dict[str, Any]:
    if isinstance(loaded, SoftHandLoaded):
        return summarise_softhand(results, loaded)
    return summarise(results, loaded)


def _write_any(
    out: Path, summary: dict[str, Any], results: list[Any], loaded: Loaded | SoftHandLoaded
) -> None:
    if isinstance(loaded, SoftHandLoaded):
        write_softhand_outputs(out, summary, results, loaded)
    else:
        write_outputs(out, summary, results, loaded)


def _describe_any(loaded: Loaded | SoftHandLoaded, n: int) -> str:
    return describe_softhand(loaded, n) if isinstance(loaded, SoftHandLoaded) else describe(loaded, n)


CAMPAIGN = Campaign(
    kind="scoop_design",
    load=load,
    plan=_plan_any,
    run_trial=_run_any,
    successes=lambda r: int(r.success),
    summarise=_summarise_any,
    write_outputs=_write_any,
    describe=_describe_any,
)
