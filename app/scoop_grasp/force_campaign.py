"""Force-sensed top grasps with the SSG (thesis ch. 7.2.1): each object of an objects file lying
free on the table at κπ/6 (κ = 1 … 12), grasped by the ch. 3 scoop grasp sliding on the table,
with the sensor grid on the scoop recording at 10 Hz from the first contact until the hand opens
(``sim_cell.plate_force_sensor``). A trial succeeds as the thesis judged it: the object puts no
force on the table 3 s after the grasp ended (the lift done), or when the carry ends if that is
sooner (the hand then opens over the drop-off); the cell's own verdict (held at the drop-off,
touching nothing but the hand) is kept beside it. Recording stops when the hand opens.

Each finished trial is written at once into ``<out>/trials/`` (``NNNN.npz`` with the maps and
times, ``NNNN.json`` with the outcome, each written to a temporary name and renamed), so a
campaign that is stopped resumes where it was: a trial whose JSON exists is not run again.
"""

from __future__ import annotations

import json
import math
import os
import time
import traceback
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from scoopcell.app.campaigns.engine import TrialProgress, run_campaign
from scoopcell.app.config.objects import load_object_set
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.planners.contact_grid import ForceGrid
from scoopcell.planners.grippers.scoop_plate_design import ScoopPlateDesign


@dataclass(frozen=True)
class ForceCampaignPlan:
    """What the campaign grasps and how it senses (units in the names)."""

    cell_path: str
    objects_path: str
    objects: tuple[str, ...]
    orientations: int = 12
    seed: int = 0
    grid_rows: int = 9
    grid_cols: int = 7
    sample_period_s: float = 0.1
    judge_after_s: float = 3.0
    object_friction: float = 0.5
    xy_jitter_m: float = 0.0
    # a designed plate (JSON, planners.grippers.scoop_plate_design); None: the flat one
    scoop_design_file: str | None = None
    scoop: str = "flat"  # the plate's name in results


@dataclass(frozen=True)
class ForceTrialSpec:
    """One force-sensed grasp, fully determined."""

    index: int
    object: str
    kappa: int
    yaw_rad: float
    xy_m: tuple[float, float]
    seed: int
    plan: ForceCampaignPlan
    out_dir: str


@dataclass
class ForceTrialResult:
    """One trial's outcome (the maps are in its .npz)."""

    index: int
    object: str
    kappa: int
    success: bool  # the thesis's rule: no force on the table judge_after_s after the grasp
    held_at_dropoff: bool  # the cell's own verdict
    outcome: str
    failed_in: str | None
    samples: int
    support_force_n: float | None
    sim_s: float
    wall_s: float
    error: str | None = None
    scoop: str = "flat"


def plan_force_trials(plan: ForceCampaignPlan, out_dir: Path) -> list[ForceTrialSpec]:
    """Every (object, κ) with its seeded position; yaw κπ/6 for 12 orientations (2πκ/n for n)."""
    bench = load_ssg_cell(Path(plan.cell_path))
    cx, cy = bench.object_area_xy_m
    rng = np.random.default_rng(plan.seed)
    specs: list[ForceTrialSpec] = []
    for name in plan.objects:
        for kappa in range(1, plan.orientations + 1):
            jitter = (
                rng.uniform(-plan.xy_jitter_m, plan.xy_jitter_m, 2) if plan.xy_jitter_m > 0 else np.zeros(2)
            )
            specs.append(
                ForceTrialSpec(
                    index=len(specs),
                    object=name,
                    kappa=kappa,
                    yaw_rad=2 * math.pi * kappa / plan.orientations,
                    xy_m=(float(cx + jitter[0]), float(cy + jitter[1])),
                    seed=int(rng.integers(0, 2**31)),
                    plan=plan,
                    out_dir=str(out_dir),
                )
            )
    return specs


def _write_atomic(path: Path, write: Any) -> None:
    tmp = path.with_name(path.name + ".tmp")
    write(tmp)
    os.replace(tmp, path)


def _save(spec: ForceTrialSpec, result: ForceTrialResult, arrays: dict[str, np.ndarray]) -> None:
    folder = Path(spec.out_dir) / "trials"
    folder.mkdir(parents=True, exist_ok=True)

    def write_npz(path: Path) -> None:
        with open(path, "wb") as f:
            np.savez_compressed(f, **arrays)  # type: ignore[arg-type]

    _write_atomic(folder / f"{spec.index:04d}.npz", write_npz)
    _write_atomic(folder / f"{spec.index:04d}.json", lambda p: p.write_text(json.dumps(asdict(result))))


def _sensed_grasp(
    spec: ForceTrialSpec, sim: Any, cell: Any
) -> tuple[ForceTrialResult, dict[str, np.ndarray]]:
    """Place the object, mount the sensors, run the grasp; the result and the recorded maps."""
    from scoopcell.app.scoop_grasp.run import bench_grasp_settings, grasp_in_sim
    from scoopcell.sim_cell.plate_force_sensor import PlateForceSensor, PlateSensorMount

    p = spec.plan
    obj = load_object_set(p.objects_path)[spec.object]
    placed = sim.world.place_object(obj, spec.xy_m, spec.yaw_rad, lateral_friction=p.object_friction)
    sim.world.advance(0.5)
    grid = ForceGrid(p.grid_rows, p.grid_cols, cell.gripper.scoop_width_m, cell.gripper.scoop_length_m)
    idx = sim.world.idx
    mount = PlateSensorMount(
        sim.world.robot,
        sim.world.scoop_links,
        cell.gripper.scoop_width_m,
        idx.finger_links,
        placed.body,
        sim.world.table,
    )
    sensor = PlateForceSensor(sim.world, mount, grid, p.sample_period_s, p.judge_after_s)
    floor_z = cell.container(cell.dropoff).pose.xyz_m[2]

    def on_event(name: str, data: dict[str, Any]) -> None:
        # a state's event comes when it has ended: the grasp ends with the lift; the hand opens
        # in the release after the carry (or in the retreat after a failure)
        if name != "scoop_grasp_state":
            return
        if data["state"] == "lift":
            sensor.grasp_ended()
        elif data["state"] == "carry" or data["outcome"] != "succeeded":
            sensor.stop()

    settings = bench_grasp_settings(cell, plane="table", objective="f_o2", seed=spec.seed % 10_000)

    def held() -> bool:
        return bool(sim.world.held_in_hand(placed, sim.arm.tcp_pose()[:3, 3], floor_z))

    rep = grasp_in_sim(sim, cell, settings, spec.object, on_event=on_event, held=held)
    sensor.stop()
    rec = sensor.recording
    result = ForceTrialResult(
        index=spec.index,
        object=spec.object,
        kappa=spec.kappa,
        success=rec.support_free and rep.failed_in not in ("perceive", "plan"),
        held_at_dropoff=rep.outcome == "done" and bool(rep.held_at_dropoff),
        outcome=rep.outcome,
        failed_in=rep.failed_in,
        samples=len(rec.times_s),
        support_force_n=rec.support_force_n,
        sim_s=round(rep.duration_s, 2),
        wall_s=0.0,
        scoop=p.scoop,
    )
    return result, rec.arrays(grid)


def run_force_trial(spec: ForceTrialSpec) -> ForceTrialResult:
    """One force-sensed grasp in a fresh bench; written to the campaign folder before returning."""
    from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell

    t0 = time.perf_counter()
    cell = load_ssg_cell(Path(spec.plan.cell_path))
    if spec.plan.scoop_design_file:
        design = ScoopPlateDesign.model_validate_json(Path(spec.plan.scoop_design_file).read_text())
        cell = cell.model_copy(update={"gripper": cell.gripper.model_copy(update={"scoop_design": design})})
    sim = build_ssg_sim_cell(cell, seed=spec.seed)
    try:
        result, arrays = _sensed_grasp(spec, sim, cell)
    except Exception as e:  # a crashed trial is a failed trial, recorded, never a lost campaign
        result = ForceTrialResult(
            spec.index,
            spec.object,
            spec.kappa,
            False,
            False,
            "error",
            None,
            0,
            None,
            0.0,
            0.0,
            f"{type(e).__name__}: {e}\n{traceback.format_exc()}",
            spec.plan.scoop,
        )
        arrays = {
            "times_s": np.zeros(0),
            "object_maps_n": np.zeros((0, spec.plan.grid_rows, spec.plan.grid_cols)),
        }
        arrays["finger_maps_n"] = arrays["object_maps_n"]
    finally:
        sim.close()
    result.wall_s = round(time.perf_counter() - t0, 2)
    _save(spec, result, arrays)
    return result


def load_trial(out_dir: Path, index: int) -> tuple[ForceTrialResult, dict[str, np.ndarray]]:
    """A finished trial's result and arrays from the campaign folder."""
    folder = out_dir / "trials"
    result = ForceTrialResult(**json.loads((folder / f"{index:04d}.json").read_text()))
    with np.load(folder / f"{index:04d}.npz") as data:
        return result, {k: data[k] for k in data.files}


def run_force_campaign(
    plan: ForceCampaignPlan, out_dir: Path, workers: int, quiet: bool = False, ray_address: str | None = None
) -> list[ForceTrialResult]:
    """Run the trials not yet in ``out_dir`` (resuming), in parallel; all results, in order."""
    specs = plan_force_trials(plan, out_dir)
    (out_dir / "trials").mkdir(parents=True, exist_ok=True)
    _write_atomic(out_dir / "plan.json", lambda p: p.write_text(json.dumps(asdict(plan), indent=1)))
    todo = [s for s in specs if not (out_dir / "trials" / f"{s.index:04d}.json").exists()]
    progress = None if quiet else TrialProgress()
    if todo:
        run_campaign(
            todo, workers, progress, ray_address, runner=run_force_trial, successes=lambda r: int(r.success)
        )
    if progress is not None:
        progress.close()
    return [load_trial(out_dir, s.index)[0] for s in specs]
