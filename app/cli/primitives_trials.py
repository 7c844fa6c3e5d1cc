"""Thesis Table 4.4 in simulation (``kind: primitives`` trials files): the novel test objects
grasped with the learned primitives of both object models — every primitive of the class each
model predicts, ``trials_per_condition`` seeded placements each — on the simulated bench.

``--json`` prints ``{"bbox": {"success", "trials", "by_strategy"}, "shape": {...},
"per_object": ...}``; ``results.md`` has Table 4.4's layout with the thesis beside. A trial
whose placement shows a class with fewer primitives than its index is not applicable (not
counted). It lives in the composition root because the bench is the scoop-grasp system's."""

from __future__ import annotations

import functools
import json
import time
import traceback
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

import numpy as np
from pydantic import Field

from scoopcell.app.campaigns.engine import Campaign, CampaignOptions, with_object_options, with_options
from scoopcell.app.cli.primitives_bench import Placement, grasp_on_bench
from scoopcell.app.config.loading import ConfigError, read_yaml, validate
from scoopcell.planners.primitives.library import PrimitivesChooser
from scoopcell.planners.specs import StrictModel

# Table 4.4: per object, each model's predicted class and successes of 5 (10 where two
# primitives of a strategy were tried) per strategy
THESIS_TABLE_4_4: dict[str, dict[str, Any]] = {
    "mango": {"bbox": ("5", "2/5", "3/5", None), "shape": ("sphere", "3/5", "4/5", None)},
    "plum": {"bbox": ("5", "1/5", "3/5", None), "shape": ("sphere", "2/5", "4/5", None)},
    "plush": {"bbox": ("4", "10/10", "10/10", None), "shape": ("sphere", "5/5", "4/5", None)},
    "cylindrical_box": {"bbox": ("2", "0/5", "5/5", "5/5"), "shape": ("cylinder", "4/5", "5/5", "4/5")},
    "spray_can": {"bbox": ("2", "3/5", "5/5", "4/5"), "shape": ("cylinder", "3/5", "5/5", "4/5")},
    "banana": {"bbox": ("4", "4/10", "4/10", None), "shape": ("cylinder", "2/5", "1/5", "4/5")},
    "scotch_tape": {"bbox": ("5", "4/5", "4/5", None), "shape": ("hollow", "4/5", "4/5", None)},
    "plastic_mug": {"bbox": ("5", "4/5", "3/5", None), "shape": ("hollow", "4/5", "5/5", None)},
    "hollow_box": {"bbox": ("3", "4/5", "5/5", None), "shape": ("hollow", "4/5", "5/5", None)},
    "mouse_box": {"bbox": ("1", "9/10", "7/10", None), "shape": ("cuboid", "9/10", "8/10", None)},
    "metal_box": {"bbox": ("5", "4/5", "5/5", None), "shape": ("cuboid", "9/10", "7/10", None)},
    "blue_box": {"bbox": ("4", "10/10", "10/10", None), "shape": ("cuboid", "9/10", "10/10", None)},
}
THESIS_TOTALS = {"bbox": (128, 170), "shape": (132, 165)}
Model = Literal["bbox", "shape"]


class PrimitivesTrialsConfig(StrictModel):
    """A ch. 4 trials file."""

    kind: Literal["primitives"]
    cell: str  # relative to the file
    objects_file: str  # relative to the file
    objects: list[str] | None = None
    models: str = "runs/primitives/models"  # scoopcell primitives fit's folder, from the working directory
    approaches: Annotated[tuple[Model, ...], Field(min_length=1)] = ("bbox", "shape")
    trials_per_condition: Annotated[int, Field(ge=1, le=100)] = 5  # per object, model and primitive
    placement_jitter_m: Annotated[float, Field(ge=0.0, le=0.1)] = 0.03
    seed: int = 4401


@dataclass(frozen=True)
class Loaded:
    """The checked file, its folder and the most primitives any class of each model has."""

    cfg: PrimitivesTrialsConfig
    path: Path
    max_primitives: dict[str, int]


@dataclass(frozen=True)
class PrimitiveTrialSpec:
    """One trial: object, model, primitive index, placement, seed, files."""

    index: int
    seed: int
    cell: str
    objects_file: str
    models: str
    object: str
    approach: str
    primitive_index: int
    placement: Placement


@dataclass
class PrimitiveTrialResult:
    """How a trial went: the class the model saw, the primitive and its strategy, whether it
    applied and whether the object was held at the drop-off, where and why it failed, the
    time of the choice (ms: the class, GMR's pre-grasp and path) and of the trial (s)."""

    index: int
    object: str
    approach: str
    primitive_index: int
    object_class: str | None
    primitive: str | None
    strategy: str | None
    applicable: bool
    success: bool
    failed_in: str | None
    reason: str | None
    choose_ms: float | None
    wall_s: float
    error: str | None = None


def load(path: Path, options: CampaignOptions) -> Loaded:
    """The checked file with the command line's options; the fitted models must exist."""
    if options.items:
        raise ConfigError(f"{path}: --items does not apply to primitives trials")
    cfg = with_options(validate(PrimitivesTrialsConfig, read_yaml(path), path), options)
    cfg = with_object_options(cfg, path, options)
    try:
        models = _models(cfg.models)
    except FileNotFoundError as e:
        raise ConfigError(f"{path}: field models: {e}") from None
    if "shape" in cfg.approaches and not (Path(cfg.models) / "shape_cnn.pt").is_file():
        raise ConfigError(
            f"{path}: field models: {cfg.models} has no shape CNN (primitives fit --epochs > 0)"
        )
    most = {a: max((len(p) for p in models[a].primitives.values()), default=0) for a in cfg.approaches}
    return Loaded(cfg, path, most)


@functools.lru_cache(maxsize=4)
def _models(model_dir: str) -> dict[str, Any]:
    from scoopcell.app.primitives.fit import load_models

    return load_models(Path(model_dir))


@functools.lru_cache(maxsize=4)
def _classifier(model_dir: str) -> Any:
    from scoopcell.app.primitives.shape_cnn import ShapeClassifier

    return ShapeClassifier(Path(model_dir))


def plan(loaded: Loaded, path: Path, per_condition: int | None) -> list[PrimitiveTrialSpec]:
    """Every object × model × primitive index × placement; the placements drawn once per
    object, so every model and primitive meets the same ones."""
    cfg = loaded.cfg
    k = per_condition or cfg.trials_per_condition
    rng = np.random.default_rng(cfg.seed)
    specs: list[PrimitiveTrialSpec] = []
    for name in cfg.objects or ():
        placements = [
            (Placement.draw(rng, cfg.placement_jitter_m), int(rng.integers(2**31))) for _ in range(k)
        ]
        for approach in cfg.approaches:
            for i in range(loaded.max_primitives[approach]):
                for placement, seed in placements:
                    specs.append(
                        PrimitiveTrialSpec(
                            len(specs),
                            seed,
                            str((path.parent / cfg.cell).resolve()),
                            str((path.parent / cfg.objects_file).resolve()),
                            cfg.models,
                            name,
                            approach,
                            i,
                            placement,
                        )
                    )
    return specs


class _TimedChooser:
    """The chooser, timing its choice."""

    def __init__(self, inner: PrimitivesChooser) -> None:
        self.inner = inner
        self.ms: float | None = None

    def choose(self, frame: Any, points: Any, primitive_index: int | None) -> Any:
        """The inner chooser's choice, timed."""
        t0 = time.perf_counter()
        try:
            return self.inner.choose(frame, points, primitive_index)
        finally:
            self.ms = (time.perf_counter() - t0) * 1e3


def run_trial(spec: PrimitiveTrialSpec) -> PrimitiveTrialResult:
    """One grasp with the learned primitive (a crash is recorded, not raised)."""
    t0 = time.perf_counter()
    try:
        models = _models(spec.models)[spec.approach]
        classify = _classifier(spec.models) if spec.approach == "shape" else None
        chooser = _TimedChooser(PrimitivesChooser(models, classify))
        g = grasp_on_bench(
            Path(spec.cell),
            Path(spec.objects_file),
            spec.object,
            spec.placement,
            chooser,
            spec.seed,
            primitive_index=spec.primitive_index,
        )
        rep = g.report
        applicable = not (rep.failed_in == "choose" and "primitives, not" in (rep.reason or ""))
        ch = rep.choice
        return PrimitiveTrialResult(
            spec.index,
            spec.object,
            spec.approach,
            spec.primitive_index,
            chooser.inner.last_class,
            None if ch is None else ch.primitive,
            None if ch is None else ch.strategy,
            applicable,
            rep.held_at_dropoff is True,
            rep.failed_in,
            rep.reason,
            chooser.ms,
            time.perf_counter() - t0,
        )
    except Exception as e:  # one crashed trial is recorded with its trace; the campaign goes on
        err = f"{type(e).__name__}: {e}\n{traceback.format_exc(limit=4)}"
        return PrimitiveTrialResult(
            spec.index,
            spec.object,
            spec.approach,
            spec.primitive_index,
            None,
            None,
            None,
            True,
            False,
            "crashed",
            str(e),
            None,
            time.perf_counter() - t0,
            err,
        )


def _count(rs: list[PrimitiveTrialResult]) -> dict[str, int]:
    return {"success": sum(r.success for r in rs), "trials": len(rs)}


def summarise(results: list[PrimitiveTrialResult], loaded: Loaded) -> dict[str, Any]:
    """Per model: successes overall and by strategy; per object: the class seen most, and by
    strategy; failures by state; the choice's median time."""
    applied = [r for r in results if r.applicable]
    out: dict[str, Any] = {}
    for a in loaded.cfg.approaches:
        rs = [r for r in applied if r.approach == a]
        strategies = sorted({r.strategy for r in rs if r.strategy})
        out[a] = {
            **_count(rs),
            "by_strategy": {s: _count([r for r in rs if r.strategy == s]) for s in strategies},
        }
        failed: dict[str, int] = {}
        for r in rs:
            if not r.success:
                failed[str(r.failed_in)] = failed.get(str(r.failed_in), 0) + 1
        out[a]["failed_in"] = failed
        out[a]["thesis"] = {"success": THESIS_TOTALS[a][0], "trials": THESIS_TOTALS[a][1]}
    out["per_object"] = {}
    for o in loaded.cfg.objects or ():
        row = {}
        for a in loaded.cfg.approaches:
            rs = [r for r in applied if r.object == o and r.approach == a]
            seen = [r.object_class for r in rs if r.object_class]
            strategies = sorted({r.strategy for r in rs if r.strategy})
            row[a] = {
                "class": max(set(seen), key=seen.count) if seen else None,
                **_count(rs),
                "by_strategy": {s: _count([r for r in rs if r.strategy == s]) for s in strategies},
            }
        out["per_object"][o] = row
    times = [r.choose_ms for r in results if r.choose_ms is not None]
    out["choose_ms_median"] = round(float(np.median(times)), 2) if times else None
    out["not_applicable"] = len(results) - len(applied)
    out["errors"] = [f"trial {r.index} ({r.object}): {r.error.splitlines()[0]}" for r in results if r.error]
    return out


def _thesis_cell(obj: str, models: tuple[str, ...]) -> str:
    """The thesis's row of Table 4.4 for ``obj``: each model's class and successes by strategy."""
    th = THESIS_TABLE_4_4.get(obj)
    if th is None:
        return ""
    parts = []
    for a in models:
        cls, *by = th[a]
        rates = ", ".join(f"{s} {r}" for s, r in zip("ABC", by, strict=True) if r)
        parts.append(f"{a} {cls}: {rates}")
    return "; ".join(parts)


def _cell(c: dict[str, int] | None) -> str:
    return "–" if not c or not c["trials"] else f"{c['success']}/{c['trials']}"


def write_outputs(
    out: Path, summary: dict[str, Any], results: list[PrimitiveTrialResult], loaded: Loaded
) -> None:
    """results.json and results.md (Table 4.4's layout, ours then the thesis's)."""
    out.mkdir(parents=True, exist_ok=True)
    (out / "results.json").write_text(
        json.dumps({"summary": summary, "trials": [asdict(r) for r in results]}, indent=1)
    )
    models = loaded.cfg.approaches
    head = "| Object | " + " | ".join(f"{a} class | {a} A | {a} B | {a} C" for a in models) + " | thesis |"
    rows = [head, "|---|" + "---|---|---|---|" * len(models) + "---|"]
    for o, per in summary["per_object"].items():
        cells = []
        for a in models:
            s = per[a]["by_strategy"]
            cells += [str(per[a]["class"]), _cell(s.get("A")), _cell(s.get("B")), _cell(s.get("C"))]
        thesis = _thesis_cell(o, models)
        rows.append(f"| {o} | " + " | ".join(cells) + f" | {thesis} |")
    total = []
    for a in models:
        s = summary[a]["by_strategy"]
        total += [f"**{_cell(summary[a])}**", _cell(s.get("A")), _cell(s.get("B")), _cell(s.get("C"))]
    rows.append("| **Total** | " + " | ".join(total) + " | bbox 128/170, shape 132/165 |")
    md = "# Grasps with learned primitives (thesis Table 4.4, in simulation)\n\n" + "\n".join(rows) + "\n"
    md += f"\nChoice (class, GMR pre-grasp and path): median {summary['choose_ms_median']} ms per grasp.\n"
    if summary["errors"]:
        md += "\nTrials that crashed:\n" + "\n".join(f"- {e}" for e in summary["errors"]) + "\n"
    (out / "results.md").write_text(md)


def describe(loaded: Loaded, n: int) -> str:
    """One line naming the campaign."""
    return f"primitives ({', '.join(loaded.cfg.approaches)}): {n} grasps with learned primitives"


CAMPAIGN = Campaign(
    kind="primitives",
    load=load,
    plan=plan,
    run_trial=run_trial,
    successes=lambda r: int(r.success),
    summarise=summarise,
    write_outputs=write_outputs,
    describe=describe,
)
