"""Seeded simulated trials of the SSG scoop grasp: thesis ch. 3.3, Experiments 1 and 2.

Experiment 1: each Table 3.3 object lying free on the table, grasped by sliding on the
table. Experiment 2: each object against the wall, grasped by sliding on the wall and, in a
second condition, on the table. Each trial builds a fresh bench, puts the object at a seeded
pose (position jitter, a yaw drawn per trial; against the wall: moved until its hull touches
the wall), runs the ``behaviors.scoop_grasp.executor`` machine end to end — perception on the
rendered RGB-D cloud, the GA plan, the force-controlled slide — and counts a grasp only
when the physics has the object in the hand at the drop-off: touching nothing but the hand,
within 20 cm of the TCP, above the drop-off box. Nothing is welded or teleported.
"""

from __future__ import annotations

import csv
import json
import math
import time
import traceback
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Annotated, Any, Literal, cast

import numpy as np
from pydantic import Field

from scoopcell.app.campaigns.engine import Campaign, CampaignOptions, with_options
from scoopcell.app.config.kinds import find_config
from scoopcell.app.config.loading import ConfigError, read_yaml, validate
from scoopcell.app.config.objects import DEFAULT_OBJECTS_FILE, load_object_set, pick_objects
from scoopcell.app.runs.recording_sources import TrialRecording
from scoopcell.app.runs.voxel_files import save_voxels
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.app.scoop_grasp.scene_voxels import scene_voxels
from scoopcell.app.scoop_grasp.wall_sides import wall_orientations
from scoopcell.planners.grippers.scoop_part import ScoopParams
from scoopcell.planners.resting_poses import turned_object
from scoopcell.planners.specs import StrictModel

# Thesis Table 3.4: Exp. 1 and Exp. 2 (wall, table) successes, with Exp. 2's trial counts.
THESIS_TABLE_3_4: dict[str, tuple[str, str, str]] = {
    "banana": ("10/10", "3/6", "5/6"),
    "apple": ("10/10", "3/3", "3/3"),
    "toy_dolphin": ("10/10", "6/6", "6/6"),
    "spring_clamp": ("9/10", "8/18", "16/18"),
    "pasta_pack": ("4/10", "7/18", "12/18"),
    "metal_mug": ("10/10", "3/3", "3/3"),
    "metal_bowl": ("10/10", "3/3", "3/3"),
    "gelatin_box": ("8/10", "6/18", "16/18"),
    "screwdriver": ("6/10", "1/6", "3/6"),
    "chips_can": ("9/10", "9/9", "9/9"),
    "plastic_funnel": ("8/10", "7/9", "9/9"),
}
SIDE_YAW_JITTER_RAD = math.radians(3.0)  # a side laid on the wall by hand: not exactly flat
THESIS_TOTALS: dict[str, str] = {"exp1": "94/110", "wall": "56/99", "table": "85/99"}


class SsgCondition(StrictModel):
    """One condition: where the object is — free on the table; against the wall at any yaw
    (``against_wall``: a box may touch it with a corner, a long object with an end); or with
    a side of its footprint flat on the wall (``side_on_wall``, as the thesis placed them: on
    each face it may rest on, each side on the wall — ``wall_orientations`` —, the distinct
    orientations in turn, ±3° each) — and the plane the scoop slides on."""

    name: Annotated[str, Field(pattern=r"^[a-z0-9_]+$")]
    placement: Literal["free", "against_wall", "side_on_wall"]
    plane: Literal["table", "wall", "auto"]


class GraspOverrides(StrictModel):
    """Execution parameters of the scoop grasp a trials file may change (units as in
    ``behaviors.scoop_grasp.executor.ScoopGraspSettings``); unset ones keep its defaults."""

    approach_height_m: Annotated[float, Field(gt=0.0, le=0.2)] | None = None
    contact_force_n: Annotated[float, Field(gt=0.0, le=50.0)] | None = None
    slide_force_n: Annotated[float, Field(gt=0.0, le=50.0)] | None = None
    slide_speed_m_s: Annotated[float, Field(gt=0.0, le=0.5)] | None = None
    slide_stop_n: Annotated[float, Field(gt=0.0, le=500.0)] | None = None
    tuck_stop_n: Annotated[float, Field(gt=0.0, le=500.0)] | None = None
    attack_rad: Annotated[float, Field(ge=0.0, le=0.5)] | None = None
    clearance_m: Annotated[float, Field(ge=0.0, le=0.1)] | None = None
    overtravel_m: Annotated[float, Field(ge=0.0, le=0.15)] | None = None
    wall_overtravel_m: Annotated[float, Field(ge=0.0, le=0.15)] | None = None
    flex_effort: Annotated[float, Field(gt=0.0, le=1.0)] | None = None
    cage_effort: Annotated[float, Field(gt=0.0, le=1.0)] | None = None
    tuck_m: Annotated[float, Field(ge=0.0, le=0.1)] | None = None
    close_scoop: bool | None = None
    slender_ratio: Annotated[float, Field(gt=0.0)] | None = None
    curl_for_tall: bool | None = None
    carry_speed_m_s: Annotated[float, Field(gt=0.0, le=0.5)] | None = None
    carry_retreat_m: Annotated[float, Field(ge=0.0, le=0.3)] | None = None
    lift_m: Annotated[float, Field(gt=0.0, le=0.4)] | None = None
    back_off_m: Annotated[float, Field(ge=0.0, le=0.15)] | None = None
    lift_clear_m: Annotated[float, Field(ge=0.0, le=0.05)] | None = None

    def values(self) -> dict[str, float | bool]:
        """The fields that are set."""
        return {k: v for k, v in self.model_dump().items() if v is not None}


class SsgTrialsConfig(StrictModel):
    """A scoop-grasp trials file (``kind: scoop_grasp``)."""

    kind: Literal["scoop_grasp"]
    experiment: Literal[1, 2]
    cell: str
    seed: int = 0
    trials_per_condition: Annotated[int, Field(ge=1, le=100)] = 10
    # side_on_wall conditions: this many trials of each orientation (the thesis's Exp. 2: 3),
    # instead of trials_per_condition per object (``--trials-per-condition`` still replaces both)
    trials_per_orientation: Annotated[int, Field(ge=1, le=30)] | None = None
    objects_file: str | None = None  # relative to the trials file; default: Table 3.3's objects
    objects: list[str] | None = None  # of the objects file; all of them when absent
    conditions: list[SsgCondition]
    objective: Literal["f_o1", "f_o2"] = "f_o2"
    xy_jitter_m: Annotated[float, Field(ge=0.0, le=0.1)] = 0.02
    object_friction: Annotated[float, Field(ge=0.0, le=2.0)] = 0.5
    grasp: GraspOverrides = GraspOverrides()

    def object_names(self) -> list[str]:
        """The objects the trials run on (``load_ssg_trials`` fills the list in)."""
        if self.objects is None:
            raise ValueError("the trials' objects are filled in by load_ssg_trials")
        return self.objects


@dataclass(frozen=True)
class SsgTrialSpec:
    """One trial, fully determined (a worker needs nothing else)."""

    index: int
    object: str
    condition: str
    placement: str
    plane: str
    objective: str
    seed: int
    xy_m: tuple[float, float]
    yaw_rad: float
    cell_path: str
    object_friction: float
    objects_path: str
    grasp: tuple[tuple[str, float], ...] = ()
    record_path: str | None = None  # trials --record: this trial's rerun recording
    # a designed scoop (thesis ch. 6) mounted in place of the SSG's own: its label and x̂
    scoop: str | None = None
    scoop_part: tuple[float, float, float, float, float] | None = None
    # where to save the scene's voxel grid seen before the grasp (the scoop-selection CNN's input)
    voxels_path: str | None = None
    # side_on_wall: the object turned from its own resting pose onto another face first
    # (R, 3x3 row-major, object frame; ``planners.resting_poses``)
    rest_rotation: tuple[float, ...] | None = None


@dataclass
class SsgTrialResult:
    """What one trial gave."""

    index: int
    object: str
    condition: str
    success: bool
    outcome: str
    failed_in: str | None
    reason: str | None
    plane: str | None
    fitness: float | None
    x: str | None
    sim_s: float
    wall_s: float
    error: str | None = None
    # After each of slide … carry (physics): what of the hand touched the object, "(off)" when
    # nothing else did, and "@x,y,z" its centre in the hand frame H (mm): a probe of each trial.
    contacts: str | None = None
    scoop: str | None = None


def load_ssg_trials(
    path: Path, cell: str | None = None, objects_file: str | None = None, pick: list[str] | None = None
) -> SsgTrialsConfig:
    """Load and check a scoop-grasp trials file: ``cell`` replaces its bench file,
    ``objects_file`` its objects (then all of that file's objects, unless ``pick`` names some;
    paths from the working directory). The objects list is filled in from the file."""
    cfg = validate(SsgTrialsConfig, read_yaml(path), path)
    upd: dict[str, Any] = {}
    if cell:
        upd["cell"] = str(Path(cell).resolve())
    if objects_file:
        upd["objects_file"] = str(find_config(Path(objects_file)).resolve())
        upd["objects"] = None
    cfg = cfg.model_copy(update=upd)
    known = load_object_set(objects_path(cfg, path))
    names = pick_objects(known, cfg.objects, f"{path}: field objects")
    if pick:
        names = pick_objects(known, pick, f"--object (objects of {objects_path(cfg, path)})")
    cfg = cfg.model_copy(update={"objects": names})
    names = [c.name for c in cfg.conditions]
    if len(set(names)) != len(names):
        raise ConfigError(f"{path}: field conditions: names repeat: {names}")
    load_ssg_cell((path.parent / cfg.cell).resolve())  # a bad bench file fails here, not in a worker
    return cfg


def objects_path(cfg: SsgTrialsConfig, path: Path) -> Path:
    """The trials' objects file (relative to the trials file ``path``; the packaged Table 3.3
    file when the trials file names none)."""
    if cfg.objects_file is None:
        return find_config(DEFAULT_OBJECTS_FILE).resolve()
    return (path.parent / cfg.objects_file).resolve()


def plan_ssg_trials(cfg: SsgTrialsConfig, path: Path, per_condition: int | None = None) -> list[SsgTrialSpec]:
    """Every (condition, object, trial) with its seeded pose; yaws spread over a half turn
    (the objects' symmetry) with a seeded offset."""
    cell_path = str((path.parent / cfg.cell).resolve())
    bench = load_ssg_cell(Path(cell_path))
    cx, cy = bench.object_area_xy_m
    k = per_condition or cfg.trials_per_condition
    objects = str(objects_path(cfg, path))
    rng = np.random.default_rng(cfg.seed)
    specs: list[SsgTrialSpec] = []
    known = (
        load_object_set(Path(objects)) if any(c.placement == "side_on_wall" for c in cfg.conditions) else {}
    )
    orientations = {name: wall_orientations(obj) for name, obj in known.items() if name in cfg.object_names()}
    for cond in cfg.conditions:
        for name in cfg.object_names():
            orients = orientations[name] if cond.placement == "side_on_wall" else ()
            n = k
            if orients and cfg.trials_per_orientation is not None and per_condition is None:
                n = cfg.trials_per_orientation * len(orients)
            offset = rng.uniform(0.0, math.pi / n)
            for t in range(n):
                jitter = rng.uniform(-cfg.xy_jitter_m, cfg.xy_jitter_m, 2)
                yaw = offset + t * math.pi / n
                rest: tuple[float, ...] | None = None
                if orients:
                    R, side_yaw = orients[t % len(orients)]
                    yaw = side_yaw + rng.uniform(-SIDE_YAW_JITTER_RAD, SIDE_YAW_JITTER_RAD)
                    rest = None if np.allclose(R, np.eye(3)) else tuple(float(v) for v in R.ravel())
                specs.append(
                    SsgTrialSpec(
                        index=len(specs),
                        object=name,
                        condition=cond.name,
                        placement=cond.placement,
                        plane=cond.plane,
                        objective=cfg.objective,
                        seed=int(rng.integers(0, 2**31)),
                        xy_m=(float(cx + jitter[0]), float(cy + jitter[1])),
                        yaw_rad=float(yaw),
                        cell_path=cell_path,
                        object_friction=cfg.object_friction,
                        objects_path=objects,
                        grasp=tuple(sorted(cfg.grasp.values().items())),
                        rest_rotation=rest,
                    )
                )
    return specs


def _crashed(spec: SsgTrialSpec, e: Exception, wall_s: float) -> SsgTrialResult:
    """The result of a trial that raised: failed, its error and where it was raised."""
    error = f"{type(e).__name__}: {e}\n{traceback.format_exc(limit=3)}"
    return SsgTrialResult(
        spec.index,
        spec.object,
        spec.condition,
        False,
        "error",
        None,
        None,
        None,
        None,
        None,
        0.0,
        wall_s,
        error,
        scoop=spec.scoop,
    )


def _contact_probe(sim: Any, placed: Any, contacts: list[str]) -> Callable[[str, dict[str, Any]], None]:
    """An event sink that notes, after each state from slide to carry, which hand parts touch
    the object, whether it is off the world, and its centre in the hand frame (mm)."""

    def probe(name: str, data: dict[str, Any]) -> None:
        if name == "scoop_grasp_state" and data["state"] in ("slide", "flex", "cage", "lift", "carry"):
            parts = "+".join(sorted(sim.world.touching_hand(placed))) or "-"
            T_hand_object = np.linalg.inv(sim.arm.tcp_pose()) @ sim.world.object_pose(placed)
            x, y, z = (round(float(v) * 1e3) for v in T_hand_object[:3, 3])
            off = "" if sim.world.touching_world(placed) else "(off)"
            contacts.append(f"{data['state']}:{parts}{off}@{x},{y},{z}")

    return probe


def place_trial_object(sim: Any, cell: Any, spec: SsgTrialSpec) -> Any:
    """Put the trial's object on the bench (``place_on_bench``): turned onto its
    ``rest_rotation`` face, at its yaw, against the wall unless ``free``. Returns the placed
    object of ``sim.world``."""
    from scoopcell.app.scoop_grasp.run import place_on_bench

    obj = load_object_set(spec.objects_path)[spec.object]
    if spec.rest_rotation is not None:
        obj = turned_object(obj, np.reshape(spec.rest_rotation, (3, 3)))
    return place_on_bench(
        sim, cell, obj, spec.xy_m, spec.yaw_rad, spec.placement != "free", spec.object_friction
    )


def run_ssg_trial(spec: SsgTrialSpec) -> SsgTrialResult:
    """Build the bench, place the object, run the scoop grasp, judge by the physics."""
    from scoopcell.app.scoop_grasp.run import bench_grasp_settings, grasp_in_sim
    from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell

    t0 = time.perf_counter()
    cell = load_ssg_cell(Path(spec.cell_path))
    if spec.scoop_part is not None:
        cell = cell.model_copy(
            update={"gripper": cell.gripper.with_scoop_part(ScoopParams.of(spec.scoop_part))}
        )
    sim = build_ssg_sim_cell(cell, seed=spec.seed)
    rec = (
        TrialRecording(Path(spec.record_path), f"trial-{spec.index}", sim.world, sim.arm.tcp_pose)
        if spec.record_path
        else None
    )
    try:
        placed = place_trial_object(sim, cell, spec)
        floor_z = cell.container(cell.dropoff).pose.xyz_m[2]

        def held() -> bool:
            return sim.world.held_in_hand(placed, sim.arm.tcp_pose()[:3, 3], floor_z)

        settings = bench_grasp_settings(
            cell, plane=spec.plane, objective=spec.objective, seed=spec.seed % 10_000, **dict(spec.grasp)
        )
        if spec.voxels_path is not None:
            save_voxels(Path(spec.voxels_path), scene_voxels(sim.camera, settings))
        contacts: list[str] = []
        probe = _contact_probe(sim, placed, contacts)

        def note(name: str, data: dict[str, Any]) -> None:
            if rec is not None:
                rec.on_task_event(name, data)
            probe(name, data)

        camera = rec.camera(sim.camera) if rec else None
        rep = grasp_in_sim(sim, cell, settings, spec.object, on_event=note, held=held, camera=camera)
        return SsgTrialResult(
            index=spec.index,
            object=spec.object,
            condition=spec.condition,
            success=rep.outcome == "done" and bool(rep.held_at_dropoff),
            outcome=rep.outcome,
            failed_in=rep.failed_in,
            reason=rep.reason,
            plane=rep.plane,
            fitness=rep.plan.fitness if rep.plan else None,
            x=json.dumps(rep.plan.x) if rep.plan else None,
            sim_s=round(rep.duration_s, 2),
            wall_s=round(time.perf_counter() - t0, 2),
            contacts=" ".join(contacts),
            scoop=spec.scoop,
        )
    except Exception as e:  # a crashed trial is a failed trial, reported, never a lost campaign
        return _crashed(spec, e, round(time.perf_counter() - t0, 2))
    finally:
        if rec is not None:
            rec.close()
        sim.close()


def failure_class(r: SsgTrialResult) -> str:
    """Why a trial failed, in one of a few classes: ``crashed``, ``not perceived``, ``no
    feasible pose``, ``out of reach`` (a motion the arm refused), ``no contact`` (the guarded
    approach never felt the plane), ``dropped`` (not in the hand at the drop-off), ``other``."""
    reason = r.reason or ""
    if r.error:
        return "crashed"
    if r.failed_in == "perceive":
        return "not perceived"
    if r.failed_in == "plan":
        return "no feasible pose"
    if "MotionRejected" in reason or "MotionBlocked" in reason:
        return "out of reach"
    if "no contact" in reason:
        return "no contact"
    if "not in the hand" in reason:
        return "dropped"
    return "other"


def summarise_ssg(results: list[SsgTrialResult], cfg: SsgTrialsConfig) -> dict[str, Any]:
    """per_object and total counts (and per condition: for Exp. 2 ``wall`` and ``table``),
    where failures happened, and the timing."""

    def count(rs: list[SsgTrialResult]) -> dict[str, int]:
        return {"success": sum(r.success for r in rs), "trials": len(rs)}

    out: dict[str, Any] = {
        "experiment": cfg.experiment,
        "per_object": {o: count([r for r in results if r.object == o]) for o in cfg.object_names()},
        "total": count(results),
    }
    for c in cfg.conditions:
        rs = [r for r in results if r.condition == c.name]
        out[c.name] = count(rs)
        out.setdefault("per_condition_object", {})[c.name] = {
            o: count([r for r in rs if r.object == o]) for o in cfg.object_names()
        }
    fails: dict[str, int] = {}
    for r in results:
        if not r.success:
            key = r.failed_in or r.outcome
            fails[key] = fails.get(key, 0) + 1
    out["failed_in"] = dict(sorted(fails.items(), key=lambda kv: -kv[1]))
    classes: dict[str, int] = {}
    for r in results:
        if not r.success:
            classes[failure_class(r)] = classes.get(failure_class(r), 0) + 1
    out["failure_classes"] = dict(sorted(classes.items(), key=lambda kv: -kv[1]))
    out["errors"] = [f"trial {r.index} ({r.object}): {r.error.splitlines()[0]}" for r in results if r.error]
    walls = [r.wall_s for r in results]
    out["wall_s_median"] = round(float(np.median(walls)), 2) if walls else None
    return out


def write_ssg_outputs(
    out_dir: Path, summary: dict[str, Any], results: list[SsgTrialResult], cfg: SsgTrialsConfig
) -> None:
    """results.json, results.csv and results.md in Table 3.4's layout with the thesis beside."""
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "results.json").write_text(
        json.dumps({"summary": summary, "trials": [asdict(r) for r in results]}, indent=1)
    )
    with (out_dir / "results.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(SsgTrialResult.__dataclass_fields__))
        w.writeheader()
        for r in results:
            w.writerow(asdict(r))
    conds = [c.name for c in cfg.conditions]
    col = {"table": 2, "wall": 1} if cfg.experiment == 2 else {}
    head = (
        "| ID | Object | " + " | ".join(f"Exp. {cfg.experiment} ({c}) ours | thesis" for c in conds) + " |\n"
    )
    head += "|---|---|" + "---|---|" * len(conds) + "\n"
    rows = []
    for i, o in enumerate(cfg.object_names(), start=1):
        cells = []
        for c in conds:
            ours = summary["per_condition_object"][c][o]
            th = THESIS_TABLE_3_4.get(o)
            thesis = th[0] if th and cfg.experiment == 1 else (th[col[c]] if th and c in col else "–")
            cells.append(f"{ours['success']}/{ours['trials']} | {thesis}")
        rows.append(f"| {i} | {o} | " + " | ".join(cells) + " |")
    tot = []
    for c in conds:
        t = summary[c]
        thesis_total = THESIS_TOTALS["exp1"] if cfg.experiment == 1 else THESIS_TOTALS.get(c, "–")
        tot.append(f"**{t['success']}/{t['trials']}** | {thesis_total}")
    rows.append("| | **TOTAL** | " + " | ".join(tot) + " |")
    md = (
        f"# Scoop-grasp trials, Experiment {cfg.experiment} (layout of thesis Table 3.4)\n\n"
        + head
        + "\n".join(rows)
        + "\n\nWhere the failed trials stopped: "
        + ", ".join(f"{k} {v}" for k, v in summary["failed_in"].items())
        + "\n\nWhy: "
        + ", ".join(f"{k} {v}" for k, v in summary["failure_classes"].items())
        + f"\n\nMedian wall time per trial: {summary['wall_s_median']} s.\n"
    )
    if summary["errors"]:
        md += "\nTrials that crashed:\n" + "\n".join(f"- {e}" for e in summary["errors"]) + "\n"
    (out_dir / "results.md").write_text(md + "\nPer object, ours beside the thesis: `ours_vs_thesis.png`.\n")
    _plot_vs_thesis(out_dir, summary, cfg)


def _thesis_rate(obj: str, experiment: int, condition: str) -> float | None:
    row = THESIS_TABLE_3_4.get(obj)
    col = 0 if experiment == 1 else {"wall": 1, "table": 2}.get(condition)
    if row is None or col is None:
        return None
    won, of = row[col].split("/")
    return int(won) / int(of)


def _plot_vs_thesis(out_dir: Path, summary: dict[str, Any], cfg: SsgTrialsConfig) -> None:
    """``ours_vs_thesis.png``: the success rate per object and condition, ours (filled) beside
    the thesis's Table 3.4 (hatched; absent for an object the thesis did not try)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    objects = cfg.object_names()
    conds = [c.name for c in cfg.conditions]
    fig, axes = plt.subplots(
        len(conds), 1, figsize=(max(6.0, 0.9 * len(objects)), 3.2 * len(conds)), squeeze=False
    )
    x = np.arange(len(objects))
    for ax, c in zip(axes[:, 0], conds, strict=True):
        per = summary["per_condition_object"][c]
        ours = [per[o]["success"] / per[o]["trials"] if per[o]["trials"] else 0.0 for o in objects]
        thesis = [_thesis_rate(o, cfg.experiment, c) for o in objects]
        ax.bar(x - 0.2, ours, 0.4, label="scoopcell (simulated)")
        ax.bar(
            x[[t is not None for t in thesis]] + 0.2,
            [t for t in thesis if t is not None],
            0.4,
            hatch="//",
            fill=False,
            label="thesis Table 3.4",
        )
        ax.set_xticks(x, objects, rotation=30, ha="right", fontsize=8)
        ax.set_ylim(0, 1.05)
        ax.set_ylabel("success rate")
        ax.set_title(f"Experiment {cfg.experiment}, {c}: {summary[c]['success']}/{summary[c]['trials']}")
        ax.legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(out_dir / "ours_vs_thesis.png", dpi=90)
    plt.close(fig)


def load_campaign(path: Path, options: CampaignOptions) -> SsgTrialsConfig:
    """A scoop-grasp trials file with the command line's options applied (it has no items
    file: ``--items`` is refused)."""
    if options.items is not None:
        raise ConfigError(f"{path}: a scoop-grasp campaign takes objects, not an items file (--items)")
    cfg = load_ssg_trials(
        path, options.cell, options.objects, list(options.object_names) if options.object_names else None
    )
    return cast(SsgTrialsConfig, with_options(cfg, options))


CAMPAIGN = Campaign(
    kind="scoop_grasp",
    load=load_campaign,
    plan=plan_ssg_trials,
    run_trial=run_ssg_trial,
    successes=lambda r: int(r.success),
    summarise=summarise_ssg,
    write_outputs=write_ssg_outputs,
    describe=lambda cfg, n: f"{n} scoop-grasp trials (thesis ch. 3.3, Experiment {cfg.experiment})",
)
