"""``scoopcell trials`` of the tray system: seeded, scripted simulated competition trials
(thesis Table 8.1). Each trial builds its own simulated cell, lays out one condition's scene
from the trial's seed, runs the tray machine and judges the result in the physics.
"""

from __future__ import annotations

import csv
import json
from dataclasses import asdict, dataclass, fields
from pathlib import Path
from typing import Annotated, Any, Literal, cast

import numpy as np
from pydantic import Field

from scoopcell.app.campaigns.engine import Campaign, CampaignOptions, _Watchdog, with_options
from scoopcell.app.config.loading import ConfigError, load_cell, load_items, read_yaml, validate
from scoopcell.app.runs.recording_sources import TrialRecording
from scoopcell.app.tray.run import tray_cell, where_is
from scoopcell.behaviors.cell_machine import CellController
from scoopcell.behaviors.tray.executor import OrderLine, TrayAssembly, TraySettings
from scoopcell.behaviors.tray.machine import TRAY_MACHINE
from scoopcell.planners.specs import StrictModel
from scoopcell.sim_cell.tray.cell import build_sim_cell
from scoopcell.sim_cell.tray.judge import SqueezeMonitor, hold_report
from scoopcell.sim_cell.tray.scenes import item_is_resting, spawn_pick_condition

PICK_CONDITIONS = ("free_n1", "constrained_n1", "target_n1", "free_n3")


PLACE_CONDITIONS = ("plate_n1", "plate_n3", "bowl_n1", "bowl_n3", "glass_n1", "glass_n3")


# Thesis Table 8.1 (real cell): successes per item and condition; trials are 5 (n=1) or 15 (n=3).
THESIS = {
    "meatball": [5, 5, 5, 15, 5, 15, 5, 15, 5, 13],
    "cookie": [4, 3, 3, 13, 5, 15, 5, 15, 5, 13],
    "carrot": [5, 4, 5, 15, 5, 15, 5, 15, 5, 15],
    "sausage": [5, 2, 5, 14, 5, 15, 5, 15, 5, 15],
    "zucchini": [5, 3, 4, 14, 5, 15, 5, 15, 3, 12],
}


class ScoreTable(StrictModel):
    """A competition's scoring: points per item placed in the right container, penalties for
    drops and damage, and a time limit per tray."""

    points_per_item_placed: float = 10.0
    penalty_per_drop: float = 5.0
    penalty_per_damaged: float = 10.0
    time_limit_per_tray_s: Annotated[float, Field(gt=0)] = 60.0


class TrialsConfig(StrictModel):
    """A trials file (see ``config/trials/competition.yaml``)."""

    kind: Literal["tray"]
    cell: str
    items: str
    seed: Annotated[int, Field(ge=0)] = 0
    trials_per_condition: Annotated[int, Field(ge=1, le=100)] = 5
    items_under_test: Annotated[list[str], Field(min_length=1)]
    sources: Annotated[list[str], Field(min_length=1)]
    pick_target: str = "plate"
    damage_force_scale: Annotated[float, Field(gt=0)] = 1.0
    score: ScoreTable = ScoreTable()


@dataclass
class TrialKey:
    """Which trial: its index, phase (pick or place), condition, item, seed, source and target
    containers, and the number of items (1 or 3)."""

    index: int
    phase: str
    condition: str
    item: str
    seed: int
    source: str
    target: str
    n: int


@dataclass
class TrialSpec(TrialKey):
    """One trial to run: its key, the files, the damage scale and the time limits (s)."""

    cell_path: str
    items_path: str
    damage_force_scale: float
    time_limit_s: float
    wall_limit_s: float = 300.0
    record_path: str | None = None  # trials --record: this trial's rerun recording

    def key(self) -> TrialKey:
        """The trial's key alone."""
        return TrialKey(**{f.name: getattr(self, f.name) for f in fields(TrialKey)})


@dataclass
class TrialResult(TrialKey):
    """What one trial got: items picked (held above the target), how many of them rested on
    the scoops vs pinched, items placed, dropped, damaged, the cycle time (s) and any error."""

    picked: int = 0
    on_scoops: int = 0
    pinched: int = 0
    placed: int = 0
    placed_in_time: int = 0
    dropped: int = 0
    damaged: int = 0
    cycle_s: float | None = None
    error: str | None = None
    family: str = ""  # the item's shape family (sphere, box, cylinder, disc)
    failure: str | None = None  # why it fell short (FAILURE_CLASSES), None when it did not


# Why a trial fell short, in the order the cell meets them: nothing seen in the source; no grasp
# or motion the planner accepts; a grasp made but nothing held above the target; held, then
# lost before the release; released, but not into the target; and food squeezed past its
# damage force (a failure even when it was placed).
FAILURE_CLASSES = (
    "not_detected",
    "plan_refused",
    "not_picked",
    "dropped_in_transfer",
    "missed_target",
    "damaged",
)


def classify_failure(res: TrialResult, events: list[str], seen_items: int) -> str | None:
    """The class of a trial's shortfall from what it did (the executor's event names, in order,
    and the most items any scan saw) and what the judge found; None for a full success."""
    wanted = 1 if res.condition == "target_n1" else res.n
    got = res.picked if res.phase == "pick" else res.placed
    if res.phase == "pick" and res.condition == "target_n1":
        got = int(res.picked == 1)
    if got >= wanted:
        return "damaged" if res.damaged else None
    if seen_items == 0:
        return "not_detected"
    if "in_hand" not in events:
        return "plan_refused"  # no grasp was made: every strategy or motion was refused
    if res.picked == 0:
        return "not_picked"
    if res.phase == "pick" or res.placed >= res.picked:
        return "not_picked"  # some of the wanted items came along, not all (and those were placed)
    return "missed_target" if "placed" in events else "dropped_in_transfer"


def run_trial(spec: TrialSpec) -> TrialResult:
    """Run one trial in a fresh simulated cell (called in a worker process)."""
    res = TrialResult(**asdict(spec.key()))
    cell = load_cell(Path(spec.cell_path))
    items = load_items(Path(spec.items_path))
    res.family = items.get(spec.item).shape
    sim = build_sim_cell(cell, items, seed=spec.seed)
    watchdog = _Watchdog(spec.wall_limit_s)
    rec = (
        TrialRecording(Path(spec.record_path), f"trial-{spec.index}", sim.world, sim.arm.tcp_pose)
        if spec.record_path
        else None
    )
    try:
        rng = np.random.default_rng(spec.seed)
        scene = "free_n3" if spec.n == 3 else ("free_n1" if spec.phase == "place" else spec.condition)
        spawned = spawn_pick_condition(
            sim.world, cell.container(spec.source), spec.item, scene, rng, cell.gripper
        )
        monitor = SqueezeMonitor(sim.world, spawned)
        judged: dict[str, Any] = {}
        ctl = CellController(
            stop_arm=sim.arm.stop, task_machine=TRAY_MACHINE, on_event=rec.on_cell_event if rec else None
        )

        events: list[str] = []
        seen = [0]

        def on_event(name: str, data: dict[str, Any]) -> None:
            events.append(name)
            if name == "scanned":
                seen[0] = max(seen[0], int(data.get("seen", 0)))
            if rec is not None:
                rec.on_task_event(name, data)
            if name == "over_target" and "reports" not in judged:
                judged["reports"] = [hold_report(sim.world, it) for it in spawned]
            if name == "placed":
                # One grasp per trial, as the thesis counts: what a multi grasp left behind is
                # not fetched by a second one. The supervisor's abort ends the order here.
                ctl.command("abort")

        wanted = 1 if spec.condition == "target_n1" else spec.n
        line = OrderLine(spec.item, wanted, spec.source, spec.target, per_grasp=wanted)
        t0 = sim.world.time_s
        executor = TrayAssembly(
            sim.arm,
            sim.gripper,
            rec.camera(sim.camera) if rec else sim.camera,
            tray_cell(cell, items),
            [line],
            ctl,
            TraySettings(max_retries=0, time_limit_s=120.0),
            on_event,
            clock=lambda: sim.world.time_s,
        )
        report = executor.run()
        sim.world.run_until(lambda: all(item_is_resting(sim.world, i) for i in spawned), 2.0)
        reports = judged.get("reports", [])
        res.picked = sum(r.held for r in reports)
        res.on_scoops = sum(r.on_scoops for r in reports)
        res.pinched = res.picked - res.on_scoops
        finals = [where_is(sim.world, it, cell) for it in spawned]
        res.placed = sum(f == spec.target for f in finals)
        res.dropped = sum(f == "dropped" for f in finals)
        limit = items.get(spec.item).compliance.damage_force_n * spec.damage_force_scale
        res.damaged = sum(v > limit for v in monitor.peak_force_n.values())
        if report.cycle_s:
            res.cycle_s = round(report.cycle_s[0], 3)
        in_time = (sim.world.time_s - t0) <= spec.time_limit_s
        res.placed_in_time = res.placed if in_time else 0
        res.failure = classify_failure(res, events, seen[0])
    except Exception as e:  # a trial that crashes is recorded, not fatal to the campaign
        res.error = f"{type(e).__name__}: {e}"
    finally:
        watchdog.cancel()
        if rec is not None:
            rec.close()
        sim.close()
    return res


def plan_trials(cfg: TrialsConfig, cfg_path: Path, per_condition: int | None = None) -> list[TrialSpec]:
    """Every trial of the protocol, seeded from the config's seed and the trial's index."""
    base = cfg_path.parent
    cell_path = str((base / cfg.cell).resolve())
    items_path = str((base / cfg.items).resolve())
    k = per_condition or cfg.trials_per_condition
    rng = np.random.default_rng(cfg.seed)
    out: list[TrialSpec] = []
    for item in cfg.items_under_test:
        for cond in PICK_CONDITIONS:
            for _ in range(k):
                n = 3 if cond == "free_n3" else 1
                src = cfg.sources[int(rng.integers(len(cfg.sources)))]
                out.append(
                    _spec(
                        len(out), "pick", cond, item, cfg, rng, src, cfg.pick_target, n, cell_path, items_path
                    )
                )
        for cond in PLACE_CONDITIONS:
            target, n_txt = cond.split("_")
            for _ in range(k):
                src = cfg.sources[int(rng.integers(len(cfg.sources)))]
                out.append(
                    _spec(
                        len(out),
                        "place",
                        cond,
                        item,
                        cfg,
                        rng,
                        src,
                        target,
                        int(n_txt[1:]),
                        cell_path,
                        items_path,
                    )
                )
    return out


def _spec(i, phase, cond, item, cfg, rng, src, target, n, cell_path, items_path) -> TrialSpec:
    return TrialSpec(
        i, phase, cond, item, int(rng.integers(2**31)), src, target, n, cell_path, items_path,
        cfg.damage_force_scale, cfg.score.time_limit_per_tray_s,
    )  # fmt: skip


def summarise(results: list[TrialResult], cfg: TrialsConfig) -> dict[str, Any]:
    """The Table 8.1 counts (items, not attempts, for n = 3), per item, damage, pinches,
    cycle times and the competition score."""

    def count(rs: list[TrialResult], phase: str) -> dict[str, int]:
        if phase == "pick":
            # A target pick counts only when the target came alone: two items is no separation.
            return {"success": sum((r.picked == 1) if r.condition == "target_n1" else min(r.picked, r.n) for r in rs),
                    "trials": sum(1 if r.condition == "target_n1" else r.n for r in rs)}  # fmt: skip
        return {"success": sum(r.placed for r in rs), "trials": sum(r.n for r in rs)}

    pick = {
        c: count([r for r in results if r.condition == c and r.phase == "pick"], "pick")
        for c in PICK_CONDITIONS
    }
    place = {
        c: count([r for r in results if r.condition == c and r.phase == "place"], "place")
        for c in PLACE_CONDITIONS
    }
    per_item: dict[str, Any] = {}
    for item in cfg.items_under_test:
        mine = [r for r in results if r.item == item]
        per_item[item] = {
            "pick": count([r for r in mine if r.phase == "pick"], "pick"),
            "place": count([r for r in mine if r.phase == "place"], "place"),
            "by_condition": {
                c: count([r for r in mine if r.condition == c and r.phase == ph], ph)
                for ph, conds in (("pick", PICK_CONDITIONS), ("place", PLACE_CONDITIONS))
                for c in conds
            },
        }
    per_family: dict[str, Any] = {}
    for fam in sorted({r.family for r in results}):
        mine = [r for r in results if r.family == fam]
        per_family[fam] = {
            "items": sorted({r.item for r in mine}),
            "pick": count([r for r in mine if r.phase == "pick"], "pick"),
            "place": count([r for r in mine if r.phase == "place"], "place"),
            "damaged": sum(r.damaged for r in mine),
        }
    failures = {c: sum(r.failure == c for r in results) for c in FAILURE_CLASSES}
    failures["crashed"] = sum(r.error is not None for r in results)
    failures_per_item = {
        item: {c: n for c in FAILURE_CLASSES if (n := sum(r.failure == c for r in results if r.item == item))}
        for item in cfg.items_under_test
    }
    cycles = [r.cycle_s for r in results if r.cycle_s is not None]
    s = cfg.score
    score = sum(
        s.points_per_item_placed * r.placed_in_time
        - s.penalty_per_drop * r.dropped
        - s.penalty_per_damaged * r.damaged
        for r in results
    )
    return {
        "pick": pick,
        "place": place,
        "pick_total": _total(pick.values()),
        "place_total": _total(place.values()),
        "per_item": per_item,
        "per_family": per_family,
        "failures": failures,
        "failures_per_item": failures_per_item,
        "damaged": sum(r.damaged for r in results),
        "pinched": sum(r.pinched for r in results if r.phase == "pick"),
        "on_scoops": sum(r.on_scoops for r in results if r.phase == "pick"),
        "dropped": sum(r.dropped for r in results),
        "errors": [f"trial {r.index}: {r.error}" for r in results if r.error],
        "cycle_s_median": round(float(np.median(cycles)), 3) if cycles else None,
        "score": round(score, 1),
        "trials": len(results),
    }


def _total(vals: Any) -> dict[str, int]:
    vals = list(vals)
    return {"success": sum(v["success"] for v in vals), "trials": sum(v["trials"] for v in vals)}


def write_outputs(out_dir: Path, summary: dict[str, Any], results: list[TrialResult], k: int) -> None:
    """results.json, results.csv, results.md (Table 8.1's layout, the thesis beside us), plots."""
    out_dir.mkdir(parents=True, exist_ok=True)
    (out_dir / "results.json").write_text(
        json.dumps({"summary": summary, "trials": [asdict(r) for r in results]}, indent=1)
    )
    with (out_dir / "results.csv").open("w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(asdict(results[0]).keys()) if results else ["index"])
        w.writeheader()
        for r in results:
            w.writerow(asdict(r))
    conds = [*PICK_CONDITIONS, *PLACE_CONDITIONS]
    head = "| Food | " + " | ".join(conds) + " |\n|---|" + "---|" * len(conds) + "\n"
    rows = []
    for item, d in summary["per_item"].items():
        cells = []
        for i, c in enumerate(conds):
            ours = d["by_condition"][c]
            th = THESIS.get(item)
            scale = k / 5.0
            thesis = f" (thesis {th[i]}/{15 if c.endswith('n3') else 5})" if th and scale == 1.0 else ""
            cells.append(f"{ours['success']}/{ours['trials']}{thesis}")
        rows.append(f"| {item} | " + " | ".join(cells) + " |")
    tot = [summary["pick"][c] for c in PICK_CONDITIONS] + [summary["place"][c] for c in PLACE_CONDITIONS]
    rows.append("| **All** | " + " | ".join(f"{t['success']}/{t['trials']}" for t in tot) + " |")
    md = (
        "# Pick-and-place trials (layout of thesis Table 8.1)\n\n"
        f"Pick total {summary['pick_total']['success']}/{summary['pick_total']['trials']} (thesis 133/150), "
        f"place total {summary['place_total']['success']}/{summary['place_total']['trials']} (thesis 291/300). "
        f"Picks resting on the scoops: {summary['on_scoops']}, pinched: {summary['pinched']}; damaged: "
        f"{summary['damaged']}; dropped: {summary['dropped']}; median cycle {summary['cycle_s_median']} s; "
        f"score {summary['score']}.\n\n" + head + "\n".join(rows) + "\n"
    )
    md += _families_md(summary)
    if summary["errors"]:
        md += "\nTrials that crashed:\n" + "\n".join(f"- {e}" for e in summary["errors"]) + "\n"
    (out_dir / "results.md").write_text(md)
    _plots(out_dir, summary, results)


def _families_md(summary: dict[str, Any]) -> str:
    """results.md's table per shape family and the count of each failure class, per item."""
    out = "\n## Per shape family\n\n| Family | Items | Pick | Place | Damaged |\n|---|---|---|---|---|\n"
    for fam, d in summary["per_family"].items():
        out += (
            f"| {fam} | {', '.join(d['items'])} | {d['pick']['success']}/{d['pick']['trials']} | "
            f"{d['place']['success']}/{d['place']['trials']} | {d['damaged']} |\n"
        )
    out += "\n## Why trials fell short\n\n| Item | " + " | ".join(FAILURE_CLASSES) + " |\n"
    out += "|---|" + "---|" * len(FAILURE_CLASSES) + "\n"
    for item, d in summary["failures_per_item"].items():
        out += f"| {item} | " + " | ".join(str(d.get(c, 0)) for c in FAILURE_CLASSES) + " |\n"
    f = summary["failures"]
    out += (
        "| **All** | " + " | ".join(str(f[c]) for c in FAILURE_CLASSES) + f" |\n\nCrashed: {f['crashed']}.\n"
    )
    return out


def _plots(out_dir: Path, summary: dict[str, Any], results: list[TrialResult]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    items = list(summary["per_item"])
    conds = [*PICK_CONDITIONS, *PLACE_CONDITIONS]
    fig, ax = plt.subplots(figsize=(11, 4))
    width = 0.8 / max(len(items), 1)
    thesis_label = "thesis Table 8.1 (real cell)"
    for i, item in enumerate(items):
        bc = summary["per_item"][item]["by_condition"]
        rates = [bc[c]["success"] / bc[c]["trials"] if bc[c]["trials"] else 0.0 for c in conds]
        x = np.arange(len(conds)) + i * width
        ax.bar(x, rates, width, label=item)
        if item in THESIS:  # the thesis's rate as a black bar-wide mark on ours
            th = [won / (15 if c.endswith("n3") else 5) for won, c in zip(THESIS[item], conds, strict=True)]
            ax.hlines(th, x - width / 2, x + width / 2, colors="black", linewidth=2, label=thesis_label)
            thesis_label = "_nolegend_"
    ax.set_xticks(np.arange(len(conds)) + 0.4 - width / 2, conds, rotation=30)
    ax.set_ylabel("success rate")
    ax.set_ylim(0, 1.12)
    ax.set_title("Success per item and condition: bars ours (simulated), black marks the thesis")
    ax.legend(ncol=len(items) + 1, fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(out_dir / "success_per_item_and_strategy.png", dpi=90)
    plt.close(fig)
    cycles = [r.cycle_s for r in results if r.cycle_s is not None]
    fig, ax = plt.subplots(figsize=(6, 3.5))
    ax.hist(cycles or [0.0], bins=20)
    ax.set_xlabel("cycle time, scan to release (s, simulated)")
    ax.set_ylabel("trials")
    fig.tight_layout()
    fig.savefig(out_dir / "cycle_time.png", dpi=90)
    plt.close(fig)


def load_trials(path: Path, cell: str | None, items: str | None) -> tuple[TrialsConfig, Path]:
    """Load a trials file; ``cell`` / ``items`` (paths from the working directory) replace its own."""
    data = read_yaml(path)
    cfg = validate(TrialsConfig, data, path)
    upd: dict[str, str] = {}
    if cell:
        upd["cell"] = str(Path(cell).resolve())
    if items:
        upd["items"] = str(Path(items).resolve())
    cfg = cfg.model_copy(update=upd)
    it = load_items((path.parent / cfg.items).resolve())
    if items:  # another menu: every item of it is under test
        cfg = cfg.model_copy(update={"items_under_test": list(it.items)})
    # Check the named items and containers now, not in a worker.
    c = load_cell((path.parent / cfg.cell).resolve())
    for name in cfg.items_under_test:
        if name not in it.items:
            raise ConfigError(
                f"{path}: field items_under_test: unknown item {name!r} (known: {sorted(it.items)})"
            )
    names = {k.name for k in c.containers}
    for name in [*cfg.sources, cfg.pick_target, "plate", "bowl", "glass"]:
        if name not in names:
            raise ConfigError(f"{path}: unknown container {name!r} (known: {sorted(names)})")
    return cfg, path


def load_campaign(path: Path, options: CampaignOptions) -> TrialsConfig:
    """A tray trials file with the command line's options applied (it has items, not grasp
    objects: ``--objects`` and ``--object`` are refused)."""
    if options.objects is not None or options.object_names:
        raise ConfigError(f"{path}: a tray campaign takes an items file (--items), not objects (--objects)")
    cfg, _ = load_trials(path, options.cell, options.items)
    return cast(TrialsConfig, with_options(cfg, options))


def tray_successes(r: TrialResult) -> int:
    """Items picked (pick trials) or placed (place trials): the progress line's count."""
    return r.placed if r.phase == "place" else r.picked


CAMPAIGN = Campaign(
    kind="tray",
    load=load_campaign,
    plan=plan_trials,
    run_trial=run_trial,
    successes=tray_successes,
    summarise=summarise,
    write_outputs=lambda out, summary, results, cfg: write_outputs(
        out, summary, results, cfg.trials_per_condition
    ),
    describe=lambda cfg, n: f"{n} tray trials (thesis Table 8.1)",
)
