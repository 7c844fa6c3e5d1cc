"""``scoopcell design scoops``: the scoop design of thesis ch. 6.2.2–6.2.3 for one hand — every
object of an objects file beside a wall at ``walls`` seeded random yaws (50 × 6 = 300 pairs with
the YCB-like set), each pair's optimal scoop by the GA in worker processes (or on Ray), then the
Gaussian mixture with K by BIC, whose means are the scoops to build (Table 6.1).

Files in the output folder: ``plan.json``; ``pairs/NNNN.json``, one per pair, written when it is
done (a stopped run resumes with the pairs not yet there; a changed plan starts afresh);
``scoops.json`` (the scoops, BIC per K, timings) and ``table_6_1.md`` beside the thesis's.
"""

from __future__ import annotations

import json
import shutil
from dataclasses import asdict, dataclass
from functools import lru_cache
from pathlib import Path
from typing import Any, Literal

import numpy as np

from scoopcell.app.campaigns.engine import TrialProgress, run_campaign
from scoopcell.app.config.objects import load_object_set
from scoopcell.app.runs.run_log import write_json_atomic
from scoopcell.app.scoop_design import HANDS
from scoopcell.planners.grippers.scoop_part import ORIGINAL_SSG_SCOOP, SCOOP_VARIABLES, ScoopParams
from scoopcell.planners.grippers.soft_hand import SoftHandSpec
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
from scoopcell.planners.hand_closure import TopGraspHand
from scoopcell.planners.scoop_design.clustering import cluster_scoops
from scoopcell.planners.scoop_design.optimise import PairOptimum, optimise_pair
from scoopcell.planners.scoop_design.top_grasp import random_wall_yaws_rad

HandName = Literal["ssg", "softhand"]

# Table 6.1 (mm, mm, mm, mm, deg)
THESIS_SCOOPS: dict[str, list[tuple[str, tuple[float, float, float, float, float]]]] = {
    "ssg": [("1A", (50, 5, 65, 55, -6)), ("1B", (55, -10, 110, 80, 15)), ("1C", (70, -15, 110, 60, -25))],
    "softhand": [
        ("2A", (35, 15, 45, 60, 0)),
        ("2B", (40, 0, 60, 80, 15)),
        ("2C", (35, -10, 75, 65, 15)),
        ("2D", (50, -5, 65, 75, 25)),
    ],
}


def top_grasp_hand(name: str) -> TopGraspHand:
    """The quasi-static hand of ``name`` (``ssg`` or ``softhand``), from its default spec."""
    if name == "ssg":
        return SoftScoopGripperSpec().top_grasp_hand()
    if name == "softhand":
        return SoftHandSpec().top_grasp_hand()
    raise ValueError(f"unknown hand {name!r}: one of {', '.join(HANDS)}")


@dataclass(frozen=True)
class ScoopDesignPlan:
    """What ``design scoops`` optimises: a hand, the objects, walls per object, the seed."""

    hand: str
    objects_path: str
    objects: tuple[str, ...]
    walls_per_object: int = 6
    seed: int = 6001


@dataclass(frozen=True)
class PairSpec:
    """One object–wall pair for a worker (``index`` orders the results)."""

    index: int
    hand: str
    objects_path: str
    object: str
    wall_yaw_rad: float
    seed: int
    out_dir: str


def plan_pairs(plan: ScoopDesignPlan, out_dir: Path) -> list[PairSpec]:
    """Every pair, its wall yaw and GA seed drawn from the plan's seed (object by object)."""
    rng = np.random.default_rng(plan.seed)
    specs: list[PairSpec] = []
    for name in plan.objects:
        for wall in random_wall_yaws_rad(rng, plan.walls_per_object):
            specs.append(
                PairSpec(
                    len(specs),
                    plan.hand,
                    plan.objects_path,
                    name,
                    float(wall),
                    int(rng.integers(2**31)),
                    str(out_dir),
                )
            )
    return specs


@lru_cache(maxsize=4)
def _objects(path: str) -> dict[str, Any]:
    return load_object_set(path)


@dataclass(frozen=True)
class PairDone:
    """What a worker sends back (the optimum itself is on disk)."""

    index: int
    scoop_contact: bool


def run_pair(spec: PairSpec) -> PairDone:
    """Optimise one pair and write ``pairs/NNNN.json`` (a worker's job)."""
    obj = _objects(spec.objects_path)[spec.object]
    result = optimise_pair(obj, top_grasp_hand(spec.hand), spec.wall_yaw_rad, spec.seed)
    write_json_atomic(Path(spec.out_dir) / "pairs" / f"{spec.index:04d}.json", asdict(result))
    return PairDone(spec.index, result.scoop_contact)


def _load_pair(path: Path) -> PairOptimum:
    return PairOptimum(**json.loads(path.read_text(encoding="utf-8")))


def optimise_pairs(
    plan: ScoopDesignPlan, out_dir: Path, workers: int, quiet: bool = False, ray_address: str | None = None
) -> list[PairOptimum]:
    """Run the pairs not yet in ``out_dir/pairs`` (all of them if the plan changed); every pair's
    optimum, in order."""
    pairs_dir = out_dir / "pairs"
    plan_file = out_dir / "plan.json"
    if plan_file.exists() and json.loads(plan_file.read_text(encoding="utf-8")) != json.loads(
        json.dumps(asdict(plan))
    ):
        shutil.rmtree(pairs_dir, ignore_errors=True)
    pairs_dir.mkdir(parents=True, exist_ok=True)
    write_json_atomic(plan_file, asdict(plan))
    specs = plan_pairs(plan, out_dir)
    todo = [s for s in specs if not (pairs_dir / f"{s.index:04d}.json").exists()]
    progress = None if quiet else TrialProgress()
    if todo:
        run_campaign(
            todo, workers, progress, ray_address, runner=run_pair, successes=lambda r: int(r.scoop_contact)
        )
    if progress is not None:
        progress.close()
    return [_load_pair(pairs_dir / f"{s.index:04d}.json") for s in specs]


def _scoop_row(label: str, p: ScoopParams, weight: float | None = None) -> dict[str, Any]:
    row: dict[str, Any] = {"scoop": label, **p.as_mm_deg()}
    if weight is not None:
        row["weight"] = round(weight, 3)
    return row


def summarise(plan: ScoopDesignPlan, pairs: list[PairOptimum], seed: int) -> dict[str, Any]:
    """The clusters of the pairs that reached the scoop (Eq. 6.1 with the scoop in contact) and
    the figures ``--json`` prints."""
    used = [p for p in pairs if p.scoop_contact]
    X = np.array([[p.x[k] for k in SCOOP_VARIABLES] for p in used]) if used else np.zeros((0, 5))
    prefix = "1" if plan.hand == "ssg" else "2"
    scoops: list[dict[str, Any]] = []
    bic: dict[int, float] = {}
    if len(X) >= 2:
        clusters = cluster_scoops(X, seed=seed)
        bic = clusters.bic
        scoops = [
            _scoop_row(f"{prefix}{chr(ord('A') + i)}", ScoopParams.of(m), float(w))
            for i, (m, w) in enumerate(zip(clusters.means, clusters.weights, strict=True))
        ]
    times = [p.time_s for p in pairs]
    return {
        "hand": plan.hand,
        "pairs": len(pairs),
        "pairs_with_scoop_contact": len(used),
        "mean_fitness": round(float(np.mean([p.fitness for p in pairs])), 4) if pairs else 0.0,
        "mean_gii": round(float(np.mean([p.gii for p in pairs])), 4) if pairs else 0.0,
        "mean_generations": round(float(np.mean([p.generations for p in pairs])), 2) if pairs else 0.0,
        "s_per_pair": round(float(np.mean(times)), 4) if times else 0.0,
        "s_per_pair_max": round(float(np.max(times)), 4) if times else 0.0,
        "k": len(scoops),
        "bic": {str(k): round(v, 2) for k, v in bic.items()},
        "scoops": scoops,
        "original": _scoop_row("OS", ORIGINAL_SSG_SCOOP) if plan.hand == "ssg" else None,
    }


def table_6_1_markdown(summary: dict[str, Any]) -> str:
    """Ours beside the thesis's Table 6.1 for this hand."""
    lines = [
        f"# Scoops for the {summary['hand']} (layout of thesis Table 6.1)",
        "",
        f"{summary['pairs']} object–wall pairs, {summary['pairs_with_scoop_contact']} with the scoop in contact "
        f"(clustered); K = {summary['k']} by BIC; {summary['s_per_pair']:.3f} s per pair on one core (thesis 170 s).",
        "",
        "| | scoop | δx [mm] | δy [mm] | l [mm] | w [mm] | γs [deg] | weight |",
        "|---|---|---|---|---|---|---|---|",
    ]
    for s in summary["scoops"]:
        lines.append(
            f"| ours | {s['scoop']} | {s['dx_mm']} | {s['dy_mm']} | {s['l_mm']} | {s['w_mm']} | {s['gamma_s_deg']} | {s['weight']} |"
        )
    for label, v in THESIS_SCOOPS[summary["hand"]]:
        lines.append(f"| thesis | {label} | {v[0]} | {v[1]} | {v[2]} | {v[3]} | {v[4]} | |")
    lines += ["", "BIC by K: " + ", ".join(f"{k}: {v}" for k, v in summary["bic"].items())]
    return "\n".join(lines) + "\n"


def design_scoops(
    plan: ScoopDesignPlan, out_dir: Path, workers: int, quiet: bool = False, ray_address: str | None = None
) -> dict[str, Any]:
    """Optimise every pair (resuming), cluster, write ``scoops.json`` and ``table_6_1.md``."""
    pairs = optimise_pairs(plan, out_dir, workers, quiet, ray_address)
    summary = summarise(plan, pairs, plan.seed)
    summary["out_dir"] = str(out_dir)
    write_json_atomic(out_dir / "scoops.json", summary)
    (out_dir / "table_6_1.md").write_text(table_6_1_markdown(summary), encoding="utf-8")
    return summary
