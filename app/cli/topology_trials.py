"""Thesis Table 7.2 in simulation (``kind: topology`` trials files): the original and the optimal
scoop, each mounted on the SSG as a designed plate (``scoopcell design topology`` writes both),
grasping each test object from the top at n orientations with the scoop's forces recorded. A
grasp succeeds as in the design campaign (no force on the table 3 s after the grasp).

It lives in the composition root because it joins two systems: the scoop-grasp system's force
campaign runs the grasps, the topology system's design is what is mounted.
"""

from __future__ import annotations

import json
from dataclasses import asdict, replace
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field

from scoopcell.app.campaigns.engine import Campaign, CampaignOptions, with_object_options, with_options
from scoopcell.app.config.loading import ConfigError, read_yaml, validate
from scoopcell.app.scoop_grasp.force_campaign import (
    ForceCampaignPlan,
    ForceTrialResult,
    ForceTrialSpec,
    plan_force_trials,
    run_force_trial,
)
from scoopcell.planners.specs import StrictModel

# Thesis Table 7.2: (original, optimal) successes of 30 grasps per object.
THESIS_TABLE_7_2: dict[str, tuple[int, int]] = {
    "triangular_toy": (24, 25),
    "bridge_toy": (19, 18),
    "mug": (14, 27),
    "sugar_box": (23, 23),
    "cracker_box": (23, 25),
    "tuna_fish_can": (18, 20),
    "apple": (26, 30),
    "banana": (10, 20),
    "mustard_bottle": (20, 25),
    "phillips_screwdriver": (12, 21),
}
SCOOPS = ("original", "optimal")


class TopologyTrialsConfig(StrictModel):
    """A Table 7.2 trials file."""

    kind: Literal["topology"]
    cell: str  # relative to the file
    objects_file: str  # relative to the file
    objects: list[str] | None = None
    design_dir: str = "runs/design/topology_ssg"  # from the working directory: design topology's --out
    trials_per_condition: Annotated[int, Field(ge=1, le=100)] = 30  # grasps per object and scoop
    seed: int = 0
    object_friction: Annotated[float, Field(ge=0.0, le=2.0)] = 0.5
    # each trial's force maps (from the working directory), in seed<seed>/<scoop>/trials/;
    # default runs/trials/<file name>/maps
    maps_dir: str | None = None


def load(path: Path, options: CampaignOptions) -> tuple[TopologyTrialsConfig, Path]:
    """The checked file (with the command line's seed and trials per condition) and its folder."""
    if options.cell or options.items:
        raise ConfigError(f"{path}: --cell and --items do not apply to topology trials")
    cfg = with_options(validate(TopologyTrialsConfig, read_yaml(path), path), options)
    cfg = with_object_options(cfg, path, options)
    for scoop in SCOOPS:
        if not (Path(cfg.design_dir) / f"scoop_{scoop}.json").exists():
            raise ConfigError(
                f"{path}: field design_dir: {cfg.design_dir}/scoop_{scoop}.json is missing: run "
                "scoopcell design topology config/design/topology_ssg.yaml first"
            )
    return cfg, path


def plan(
    loaded: tuple[TopologyTrialsConfig, Path], path: Path, per_condition: int | None
) -> list[ForceTrialSpec]:
    """Each scoop × object × orientation (2πκ/n, n = the trials per object), seeded."""
    cfg, _ = loaded
    # one folder per seed: a campaign on another seed keeps the first one's maps
    out_root = (
        Path(cfg.maps_dir) if cfg.maps_dir else Path("runs") / "trials" / path.stem / "maps"
    ) / f"seed{cfg.seed}"
    specs: list[ForceTrialSpec] = []
    for scoop in SCOOPS:
        force_plan = ForceCampaignPlan(
            cell_path=str((path.parent / cfg.cell).resolve()),
            objects_path=str((path.parent / cfg.objects_file).resolve()),
            objects=tuple(cfg.objects or ()),
            orientations=per_condition or cfg.trials_per_condition,
            seed=cfg.seed,
            object_friction=cfg.object_friction,
            scoop_design_file=str((Path(cfg.design_dir) / f"scoop_{scoop}.json").resolve()),
            scoop=scoop,
        )
        for s in plan_force_trials(force_plan, out_root / scoop):
            specs.append(replace(s, index=len(specs)))
    return specs


def summarise(results: list[ForceTrialResult], loaded: tuple[TopologyTrialsConfig, Path]) -> dict[str, Any]:
    """{"optimal": {success, trials}, "original": {...}, "per_object": {object: {scoop: ...}}}."""
    cfg, _ = loaded

    def count(rs: list[ForceTrialResult]) -> dict[str, int]:
        return {"success": sum(r.success for r in rs), "trials": len(rs)}

    out: dict[str, Any] = {s: count([r for r in results if r.scoop == s]) for s in SCOOPS}
    out["per_object"] = {
        o: {s: count([r for r in results if r.scoop == s and r.object == o]) for s in SCOOPS}
        for o in cfg.objects or ()
    }
    out["held_at_dropoff"] = {s: sum(r.held_at_dropoff for r in results if r.scoop == s) for s in SCOOPS}
    out["errors"] = [f"trial {r.index} ({r.object}): {r.error.splitlines()[0]}" for r in results if r.error]
    return out


def write_outputs(out: Path, summary: dict[str, Any], results: list[ForceTrialResult], loaded: Any) -> None:
    """results.json and results.md in Table 7.2's layout with the thesis beside."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(
        json.dumps({"summary": summary, "trials": [asdict(r) for r in results]}, indent=1)
    )
    rows = ["| Object | ID | original ours | thesis | optimal ours | thesis |", "|---|---|---|---|---|---|"]
    for i, (o, per) in enumerate(summary["per_object"].items(), start=1):
        th = THESIS_TABLE_7_2.get(o)
        cell = [f"{per[s]['success']}/{per[s]['trials']}" for s in SCOOPS]
        rows.append(
            f"| {o} | {i} | {cell[0]} | {f'{th[0]}/30' if th else '–'} | {cell[1]} | {f'{th[1]}/30' if th else '–'} |"
        )
    t = [f"**{summary[s]['success']}/{summary[s]['trials']}**" for s in SCOOPS]
    rows.append(f"| **Total** | | {t[0]} | 189/300 | {t[1]} | 232/300 |")
    md = "# Original vs optimal scoop (layout of thesis Table 7.2)\n\n" + "\n".join(rows) + "\n"
    md += f"\nHeld at the drop-off (the cell's own judge): original {summary['held_at_dropoff']['original']}, optimal {summary['held_at_dropoff']['optimal']}.\n"
    if summary["errors"]:
        md += "\nTrials that crashed:\n" + "\n".join(f"- {e}" for e in summary["errors"]) + "\n"
    (out / "results.md").write_text(md)


def describe(loaded: tuple[TopologyTrialsConfig, Path], n: int) -> str:
    """One line naming the campaign."""
    cfg, _ = loaded
    return (
        f"Table 7.2: {n} force-sensed grasps, original and optimal scoop ({len(cfg.objects or ())} objects)"
    )


CAMPAIGN = Campaign(
    kind="topology",
    load=load,
    plan=plan,
    run_trial=run_force_trial,
    successes=lambda r: int(r.success),
    summarise=summarise,
    write_outputs=write_outputs,
    describe=describe,
)
