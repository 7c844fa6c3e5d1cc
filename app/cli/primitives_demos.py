"""``scoopcell demos generate``: synthetic demonstrations on the simulated bench (a campaign of
seeded attempts in worker processes), written as a dataset (``app.primitives.dataset``)."""

from __future__ import annotations

import math
import time
import traceback
from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from scoopcell.app.campaigns.engine import TrialProgress, run_campaign
from scoopcell.app.cli.primitives_bench import Placement, grasp_on_bench
from scoopcell.app.config.loading import read_yaml, validate
from scoopcell.app.config.objects import load_object_set, pick_objects
from scoopcell.app.primitives.dataset import Episode, write_dataset
from scoopcell.app.primitives.demonstrator import SyntheticUser, UserStyle
from scoopcell.planners.specs import StrictModel


class DemosConfig(StrictModel):
    """A synthetic-demonstrations file (``config/primitives/demos_synthetic.yaml``)."""

    kind: Literal["primitives"]
    cell: str  # relative to the file
    objects_file: str  # relative to the file
    objects: list[str] | None = None
    users: Annotated[int, Field(ge=1, le=100)] = 6
    attempts_per_user_and_object: Annotated[int, Field(ge=1, le=100)] = 5
    directions_deg: Annotated[tuple[float, ...], Field(min_length=1)] = (0.0, 90.0, -90.0)
    placement_jitter_m: Annotated[float, Field(ge=0.0, le=0.1)] = 0.03
    fps: Annotated[float, Field(gt=0.0, le=500.0)] = 25.0
    seed: int = 4001


@dataclass(frozen=True)
class DemoSpec:
    """One attempt: which object, user (and the seed of their style), direction, placement."""

    index: int
    seed: int
    cell: str
    objects_file: str
    object: str
    user: int
    style_seed: int
    phi_rad: float
    placement: Placement
    fps: float


@dataclass
class DemoResult:
    """An attempt's outcome: the episode (None where the grasp never reached its pre-grasp),
    where it failed, why, and the wall time."""

    index: int
    object: str
    user: int
    held: bool
    episode: Episode | None
    failed_in: str | None
    reason: str | None
    wall_s: float


def plan_demos(cfg: DemosConfig, path: Path) -> list[DemoSpec]:
    """Every attempt of the file, seeded: users' styles from the file's seed, each attempt's
    direction and placement from its own."""
    objects_path = (path.parent / cfg.objects_file).resolve()
    names = pick_objects(load_object_set(objects_path), cfg.objects, f"{path}: field objects")
    rng = np.random.default_rng(cfg.seed)
    style_seeds = rng.integers(0, 2**31, cfg.users)
    specs: list[DemoSpec] = []
    for name in names:
        for u in range(cfg.users):
            for _ in range(cfg.attempts_per_user_and_object):
                seed = int(rng.integers(0, 2**31))
                r = np.random.default_rng(seed)
                specs.append(
                    DemoSpec(
                        index=len(specs),
                        seed=seed,
                        cell=str((path.parent / cfg.cell).resolve()),
                        objects_file=str(objects_path),
                        object=name,
                        user=u,
                        style_seed=int(style_seeds[u]),
                        phi_rad=math.radians(float(r.choice(cfg.directions_deg))),
                        placement=Placement.draw(r, cfg.placement_jitter_m),
                        fps=cfg.fps,
                    )
                )
    return specs


def run_demo(spec: DemoSpec) -> DemoResult:
    """One synthetic user's attempt on the bench (a crash is recorded, not raised)."""
    t0 = time.monotonic()
    try:
        name = f"user{spec.user}"
        style = UserStyle.sample(name, np.random.default_rng(spec.style_seed))
        user = SyntheticUser(style, None, spec.phi_rad, spec.seed)
        g = grasp_on_bench(
            Path(spec.cell),
            Path(spec.objects_file),
            spec.object,
            spec.placement,
            user,
            spec.seed,
            fps=spec.fps,
            user=name,
        )
        held = g.report.held_at_dropoff is True
        return DemoResult(
            spec.index,
            spec.object,
            spec.user,
            held,
            g.episode,
            g.report.failed_in,
            g.report.reason,
            time.monotonic() - t0,
        )
    except Exception as e:  # a crashed attempt is one failed demonstration, with its trace
        why = f"{type(e).__name__}: {e}\n{traceback.format_exc(limit=4)}"
        return DemoResult(
            spec.index, spec.object, spec.user, False, None, "crashed", why, time.monotonic() - t0
        )


def generate_demos(
    config_path: Path, out: Path, workers: int, ray_address: str | None = None
) -> dict[str, Any]:
    """Run every attempt of the file and write the held ones as a dataset at ``out``; the
    counts per object and strategy."""
    cfg = validate(DemosConfig, read_yaml(config_path), config_path)
    specs = plan_demos(cfg, config_path)
    progress = TrialProgress()
    try:
        results = run_campaign(
            specs, workers, progress, ray_address, runner=run_demo, successes=lambda r: int(r.held)
        )
    finally:
        progress.close()
    episodes = [r.episode for r in results if r.episode is not None]
    kept = [e for e in episodes if e.held]
    write_dataset(
        out,
        kept,
        round(cfg.fps),
        {
            "attempts": len(results),
            "synthetic": True,
            "config": cfg.model_dump(mode="json"),
            "crashed": sum(r.failed_in == "crashed" for r in results),
        },
    )
    per_object: dict[str, dict[str, int]] = {}
    for r in results:
        row = per_object.setdefault(r.object, {"attempts": 0, "kept": 0})
        row["attempts"] += 1
        row["kept"] += int(r.held)
    by_strategy: dict[str, int] = {}
    for e in kept:
        by_strategy[str(e.strategy)] = by_strategy.get(str(e.strategy), 0) + 1
    failures: dict[str, int] = {}
    for r in results:
        if not r.held:
            failures[str(r.failed_in)] = failures.get(str(r.failed_in), 0) + 1
    return {
        "dataset": str(out),
        "attempts": len(results),
        "kept": len(kept),
        "by_strategy": by_strategy,
        "failed_in": failures,
        "per_object": per_object,
    }
