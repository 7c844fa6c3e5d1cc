"""Thesis ch. 6.3.3 (Experiment 3) in simulation: ``kind: scoop_design`` trials files with
``hand: softhand`` — the SoftHand's top grasp of an object against a wall, with a designed scoop
on its palm (``scoop``: the scoop of ``scoops_file`` whose planned grasp scores best on the scene
the camera sees) and bare (``bare``), at the same seeded placements. ``--json`` prints
``{"scoop": {"success", "trials"}, "bare": {...}, "per_object": ..., "chosen": ...}``.

It lives in the composition root beside the SSG's ch. 6 trials (``scoop_design_trials``, which
hands it these files): the placements against the wall are the scoop-grasp system's."""

from __future__ import annotations

import json
import math
import time
import traceback
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from scoopcell.app.campaigns.engine import CampaignOptions, with_object_options, with_options
from scoopcell.app.config.loading import ConfigError, read_yaml, validate
from scoopcell.app.config.objects import load_object_set
from scoopcell.app.runs.recording_sources import TrialRecording
from scoopcell.app.scoop_design.bench_file import SoftHandCellFile, load_softhand_cell
from scoopcell.planners.grippers.scoop_part import ScoopParams
from scoopcell.planners.specs import StrictModel

CONDITIONS = ("scoop", "bare")
THESIS_EXP3 = {"scoop": 0.79, "bare": 0.40}  # Fig. 6.9b, the SoftHand with and without its scoops


class SoftHandTrialsConfig(StrictModel):
    """A ch. 6.3.3 trials file."""

    kind: Literal["scoop_design"]
    hand: Literal["softhand"]
    cell: str  # relative to the file
    objects_file: str  # relative to the file
    objects: list[str] | None = None
    scoops_file: str = "runs/design/scoops_softhand/scoops.json"  # from the working directory
    trials_per_condition: Annotated[int, Field(ge=1, le=100)] = 10  # per object and condition
    seed: int = 0
    xy_jitter_m: Annotated[float, Field(ge=0.0, le=0.1)] = 0.02
    object_friction: Annotated[float, Field(ge=0.0, le=2.0)] = 0.5


def _xhat(p: ScoopParams) -> tuple[float, float, float, float, float]:
    a, b, c, d, e = (float(v) for v in p.vector())
    return (a, b, c, d, e)


@dataclass(frozen=True)
class SoftHandLoaded:
    """The checked file, its folder and the designed scoops (x̂ by label)."""

    cfg: SoftHandTrialsConfig
    path: Path
    scoops: dict[str, tuple[float, float, float, float, float]]


def load_softhand(path: Path, options: CampaignOptions) -> SoftHandLoaded:
    """The checked file (with the command line's options) and its scoops."""
    if options.items:
        raise ConfigError(f"{path}: --items does not apply to scoop-design trials")
    cfg = with_options(validate(SoftHandTrialsConfig, read_yaml(path), path), options)
    cfg = with_object_options(cfg, path, options)
    load_softhand_cell((path.parent / cfg.cell).resolve())  # a bad bench file fails here, not in a worker
    scoops_path = Path(cfg.scoops_file)
    if not scoops_path.exists():
        raise ConfigError(
            f"{path}: field scoops_file: {scoops_path} is missing: run scoopcell design scoops --hand softhand first"
        )
    rows = json.loads(scoops_path.read_text(encoding="utf-8")).get("scoops") or []
    if not rows:
        raise ConfigError(f"{path}: field scoops_file: {scoops_path} holds no scoop")
    scoops = {str(r["scoop"]): _xhat(ScoopParams.from_mm_deg(r)) for r in rows}
    return SoftHandLoaded(cfg, path, scoops)


@dataclass(frozen=True)
class SoftHandTrialSpec:
    """One trial: the object, where it stands against the wall, the condition, the scoops to
    choose from (``scoop``) and the seeds."""

    index: int
    object: str
    condition: str
    xy_m: tuple[float, float]
    yaw_rad: float
    seed: int
    cell_path: str
    objects_path: str
    object_friction: float
    scoops: tuple[tuple[str, tuple[float, float, float, float, float]], ...]
    record_path: str | None = None  # trials --record: this trial's rerun recording


@dataclass(frozen=True)
class SoftHandTrialResult:
    """What one trial gave."""

    index: int
    object: str
    condition: str
    scoop: str | None
    success: bool
    outcome: str
    failed_in: str | None
    reason: str | None
    gii: float | None
    wall_s: float
    error: str | None = None


def plan_softhand(loaded: SoftHandLoaded, path: Path, per_condition: int | None) -> list[SoftHandTrialSpec]:
    """Every object × placement × {scoop, bare}; the placements drawn once per object (yaws
    spread over a half turn), so both conditions meet the same ones."""
    cfg = loaded.cfg
    cell_path = str((path.parent / cfg.cell).resolve())
    cx, cy = load_softhand_cell(Path(cell_path)).object_area_xy_m
    k = per_condition or cfg.trials_per_condition
    rng = np.random.default_rng(cfg.seed)
    specs: list[SoftHandTrialSpec] = []
    for name in cfg.objects or ():
        offset = rng.uniform(0.0, math.pi / k)
        poses = [
            (
                (
                    float(cx + rng.uniform(-cfg.xy_jitter_m, cfg.xy_jitter_m)),
                    float(cy + rng.uniform(-cfg.xy_jitter_m, cfg.xy_jitter_m)),
                ),
                offset + t * math.pi / k,
                int(rng.integers(2**31)),
            )
            for t in range(k)
        ]
        for cond in CONDITIONS:
            for xy, yaw, seed in poses:
                specs.append(
                    SoftHandTrialSpec(
                        len(specs),
                        name,
                        cond,
                        xy,
                        float(yaw),
                        seed,
                        cell_path,
                        str((path.parent / cfg.objects_file).resolve()),
                        cfg.object_friction,
                        tuple(loaded.scoops.items()) if cond == "scoop" else (),
                    )
                )
    return specs


def _bench(spec: SoftHandTrialSpec, scoop: ScoopParams | None) -> tuple[Any, SoftHandCellFile, Any]:
    """The bench (with ``scoop``) and the trial's object placed against its wall, settled."""
    from scoopcell.app.scoop_grasp.run import against_wall_xy
    from scoopcell.sim_cell.scoop_design.softhand_bench import build_softhand_sim_cell

    cell = load_softhand_cell(Path(spec.cell_path))
    sim = build_softhand_sim_cell(cell, scoop, seed=spec.seed)
    obj = load_object_set(spec.objects_path)[spec.object]
    xy = against_wall_xy(cell, obj, spec.xy_m, spec.yaw_rad)
    placed = sim.world.place_object(obj, xy, spec.yaw_rad, lateral_friction=spec.object_friction)
    sim.world.advance(0.5)
    return sim, cell, placed


def choose_scoop(spec: SoftHandTrialSpec) -> str:
    """The scoop whose planned grasp (``plan_with_scoop``) scores best on the scene the bench's
    camera sees (the bare bench: the camera sees the object and the wall, not the hand); the
    first where none has a plan."""
    from scoopcell.behaviors.scoop_design.wall_scene import perceive_wall_scene
    from scoopcell.planners.scoop_design.hand_pose import plan_with_scoop

    names = [s for s, _ in spec.scoops]
    if len(names) == 1:
        return names[0]
    sim, cell, _ = _bench(spec, None)
    try:
        s = _settings(cell, None, spec.seed)
        scene = perceive_wall_scene(
            sim.camera.read_rgbd(), s.workspace_lo_m, s.workspace_hi_m, seed=spec.seed
        )
        hand = cell.gripper.top_grasp_hand()
        score = {}
        for name, x in spec.scoops:
            plan = plan_with_scoop(scene.obj, hand, ScoopParams.of(x), scene.wall_yaw_rad)
            score[name] = -1.0 if plan is None else plan.fitness
        return max(names, key=lambda n: score[n])
    except ValueError:
        return names[0]
    finally:
        sim.close()


def _settings(cell: SoftHandCellFile, scoop: ScoopParams | None, seed: int) -> Any:
    from scoopcell.app.scoop_grasp.run import dropoff_pose
    from scoopcell.behaviors.scoop_design.top_grasp import TopGraspSettings

    wall = cell.furniture_box(cell.wall)
    top = float(wall.pose.xyz_m[2] + wall.size_m[2] / 2)
    # the cloud cropped to the wall's face and below its top: the top's strip would be the
    # largest cluster left once the table and the face are planes
    hi = (cell.wall_face_x_m() + 0.01, 0.27, top - 0.01)
    return TopGraspSettings(scoop, dropoff_pose(cell, 0.2), top, seed=seed % 10_000, workspace_hi_m=hi)


def run_softhand_trial(spec: SoftHandTrialSpec) -> SoftHandTrialResult:
    """One trial in a worker: the scoop chosen (``scoop``), the bench built, the top grasp run,
    judged by the physics at the drop-off."""
    from scoopcell.behaviors.scoop_design.order import run_top_grasp

    t0 = time.perf_counter()
    label: str | None = None
    try:
        label = choose_scoop(spec) if spec.condition == "scoop" else None
        scoop = ScoopParams.of(dict(spec.scoops)[label]) if label else None
        sim, cell, placed = _bench(spec, scoop)
        rec = (
            TrialRecording(Path(spec.record_path), f"trial-{spec.index}", sim.world, sim.arm.tcp_pose)
            if spec.record_path
            else None
        )
        try:
            floor_z = cell.container(cell.dropoff).pose.xyz_m[2]

            def held() -> bool:
                return bool(sim.world.held_in_hand(placed, sim.arm.tcp_pose()[:3, 3], floor_z))

            rep = run_top_grasp(
                sim.arm,
                sim.hand,
                sim.camera if rec is None else rec.camera(sim.camera),
                cell.gripper.top_grasp_hand(),
                _settings(cell, scoop, spec.seed),
                tuple(cell.arm.home_q_rad),
                spec.object,
                on_event=None if rec is None else rec.on_task_event,
                held=held,
                clock=lambda: sim.world.time_s,
            )
        finally:
            if rec is not None:
                rec.close()
            sim.close()
        return SoftHandTrialResult(
            spec.index,
            spec.object,
            spec.condition,
            label,
            rep.outcome == "done" and bool(rep.held_at_dropoff),
            rep.outcome,
            rep.failed_in,
            rep.reason,
            None if rep.plan is None else round(rep.plan.gii, 4),
            round(time.perf_counter() - t0, 2),
        )
    except Exception as e:  # a crashed trial is a failed trial, reported
        err = f"{type(e).__name__}: {e}\n{traceback.format_exc(limit=3)}"
        return SoftHandTrialResult(
            spec.index,
            spec.object,
            spec.condition,
            label,
            False,
            "error",
            None,
            None,
            None,
            round(time.perf_counter() - t0, 2),
            err,
        )


def summarise_softhand(results: list[SoftHandTrialResult], loaded: SoftHandLoaded) -> dict[str, Any]:
    """Successes per condition and per object, the scoops chosen, where the failures were."""

    def count(rs: list[SoftHandTrialResult]) -> dict[str, int]:
        return {"success": sum(r.success for r in rs), "trials": len(rs)}

    out: dict[str, Any] = {c: count([r for r in results if r.condition == c]) for c in CONDITIONS}
    out["hand"] = "softhand"
    out["scoops"] = {k: [round(v, 6) for v in x] for k, x in loaded.scoops.items()}
    out["per_object"] = {
        o: {c: count([r for r in results if r.condition == c and r.object == o]) for c in CONDITIONS}
        for o in loaded.cfg.objects or ()
    }
    out["chosen"] = {
        o: sorted({str(r.scoop) for r in results if r.object == o and r.condition == "scoop"})
        for o in loaded.cfg.objects or ()
    }
    failed: dict[str, dict[str, int]] = {c: {} for c in CONDITIONS}
    for r in results:
        if not r.success:
            key = r.failed_in or r.outcome
            failed[r.condition][key] = failed[r.condition].get(key, 0) + 1
    out["failed_in"] = failed
    out["thesis"] = THESIS_EXP3
    out["errors"] = [f"trial {r.index} ({r.object}): {r.error.splitlines()[0]}" for r in results if r.error]
    return out


def write_softhand_outputs(
    out: Path, summary: dict[str, Any], results: list[SoftHandTrialResult], loaded: SoftHandLoaded
) -> None:
    """results.json and results.md (per object and condition; the thesis's Fig. 6.9b beside)."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(
        json.dumps({"summary": summary, "trials": [asdict(r) for r in results]}, indent=1)
    )
    rows = ["| Object (scoop) | with scoop | bare |", "|---|---|---|"]
    for o, per in summary["per_object"].items():
        rows.append(
            f"| {o} ({', '.join(summary['chosen'][o])}) | "
            + " | ".join(f"{per[c]['success']}/{per[c]['trials']}" for c in CONDITIONS)
            + " |"
        )
    rows.append(
        "| **Total** | "
        + " | ".join(f"**{summary[c]['success']}/{summary[c]['trials']}**" for c in CONDITIONS)
        + " |"
    )
    md = (
        "# The SoftHand's top grasps against a wall, with and without a designed scoop (thesis ch. 6.3.3)\n\n"
    )
    md += "\n".join(rows) + "\n"
    md += f"\nThesis, Experiment 3 (Fig. 6.9b): with the scoops {THESIS_EXP3['scoop']:.0%}, without {THESIS_EXP3['bare']:.0%}.\n"
    md += f"\nWhere the failures were: {json.dumps(summary['failed_in'])}\n"
    if summary["errors"]:
        md += "\nTrials that crashed:\n" + "\n".join(f"- {e}" for e in summary["errors"]) + "\n"
    (out / "results.md").write_text(md)


def describe_softhand(loaded: SoftHandLoaded, n: int) -> str:
    """One line naming the campaign."""
    return f"SoftHand top grasps against a wall: {n} trials, with scoop ({', '.join(loaded.scoops)}) and bare"
