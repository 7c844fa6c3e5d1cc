"""The topology design file (``kind: topology``): the force campaign's cell, objects and
sensing, the analysis's threshold and clusters, and SIMP's settings (units in the names)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field

from scoopcell.app.config.loading import read_yaml, validate
from scoopcell.app.config.objects import load_object_set, pick_objects
from scoopcell.planners.specs import StrictModel


class SensingConfig(StrictModel):
    """The sensor grid on the scoop and how a grasp is judged (thesis Table 7.1)."""

    grid_rows: Annotated[int, Field(ge=2, le=40)] = 9  # along the scoop's length
    grid_cols: Annotated[int, Field(ge=2, le=40)] = 7  # across its width
    sample_hz: Annotated[float, Field(gt=0.0, le=240.0)] = 10.0
    judge_after_s: Annotated[float, Field(ge=0.0, le=30.0)] = 3.0


class AnalysisConfig(StrictModel):
    """Blobs and clusters: the threshold is the largest force a finger put on the scoop over the
    campaign, or ``min_threshold_n`` when larger (PyBullet's fingers never press the scoop: the
    hand has no self-collision)."""

    min_threshold_n: Annotated[float, Field(ge=0.0)] = 0.5
    upsample: Annotated[int, Field(ge=1, le=32)] = 8
    k_candidates: tuple[Annotated[int, Field(ge=2, le=10)], ...] = (2, 3, 4, 5)


class SimpConfig(StrictModel):
    """SIMP on the scoop plate (thesis: V* 0.5, ≤ 150 iterations, tolerance 1e-3)."""

    volume_fraction: Annotated[float, Field(gt=0.0, le=1.0)] = 0.5
    penalty: Annotated[float, Field(ge=1.0, le=6.0)] = 3.0
    filter_radius_el: Annotated[float, Field(ge=1.0, le=10.0)] = 1.5
    max_iterations: Annotated[int, Field(ge=1, le=1000)] = 150
    tolerance: Annotated[float, Field(gt=0.0)] = 1e-3
    element_size_m: Annotated[float, Field(gt=0.0005, le=0.02)] = 0.002


class LoopConfig(StrictModel):
    """The loop closed: after the first design, ``iterations`` rounds each mounting the last
    optimal scoop, re-running its grasps (on ``objects`` at ``orientations``; default: the
    campaign's) and optimising again from the new force maps."""

    iterations: Annotated[int, Field(ge=0, le=10)] = 0
    objects: list[str] | None = None
    orientations: Annotated[int, Field(ge=1, le=72)] | None = None


class TopologyConfig(StrictModel):
    """A topology design file."""

    kind: Literal["topology"]
    cell: str  # relative to the file
    objects_file: str  # relative to the file
    objects: list[str] | None = None  # of the objects file; all when absent
    orientations: Annotated[int, Field(ge=1, le=72)] = 12
    seed: int = 0
    object_friction: Annotated[float, Field(ge=0.0, le=2.0)] = 0.5
    xy_jitter_m: Annotated[float, Field(ge=0.0, le=0.1)] = 0.0
    sensing: SensingConfig = SensingConfig()
    analysis: AnalysisConfig = AnalysisConfig()
    simp: SimpConfig = SimpConfig()
    loop: LoopConfig = LoopConfig()


def load_topology_config(path: Path) -> tuple[TopologyConfig, Path, Path, list[str]]:
    """The checked file, its cell and objects paths (absolute) and the objects it grasps."""
    cfg = validate(TopologyConfig, read_yaml(path), path)
    cell = (path.parent / cfg.cell).resolve()
    objects = (path.parent / cfg.objects_file).resolve()
    known = load_object_set(objects)
    names = pick_objects(known, cfg.objects, f"{path}: field objects")
    if cfg.loop.objects:
        pick_objects(known, cfg.loop.objects, f"{path}: field loop.objects")
    return cfg, cell, objects, names
