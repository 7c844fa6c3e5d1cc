"""Scoop-grasp task files (``kind: scoop_grasp``): the bench, where run folders go, the seed,
the objective and a time limit; and the lines of a grasp order as ``start`` carries them."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field

from scoopcell.app.config.loading import read_yaml, validate
from scoopcell.app.scoop_grasp.bench_file import SsgCellFile, load_ssg_cell
from scoopcell.planners.specs import StrictModel

MAX_ORDER_LINES = 50


class GraspTask(StrictModel):
    """A served scoop-grasp task (see ``config/tasks/ssg_grasp.yaml``)."""

    kind: Literal["scoop_grasp"]
    cell: str
    runs_dir: str = "runs"
    seed: Annotated[int, Field(ge=0)] = 0
    objective: Literal["f_o1", "f_o2"] = "f_o2"
    time_limit_s: Annotated[float, Field(gt=0.0)] = 600.0


class GraspLineConfig(StrictModel):
    """One line of a grasp order: the object (a name for its hull; the camera finds it) and
    the plane to slide on (``auto``: the one whose plan scores best)."""

    object: Annotated[str, Field(pattern=r"^[A-Za-z0-9_\-]{1,64}$")]
    plane: Literal["table", "wall", "auto"] = "table"


class GraspOrder(StrictModel):
    """The ``start`` payload of a scoop-grasp service."""

    order: Annotated[list[GraspLineConfig], Field(min_length=1, max_length=MAX_ORDER_LINES)]


@dataclass(frozen=True)
class ResolvedGraspTask:
    """A grasp task with its bench file loaded."""

    path: Path
    task: GraspTask
    cell: SsgCellFile
    cell_path: Path


def load_grasp_task(path: Path) -> ResolvedGraspTask:
    """Load and check a scoop-grasp task file and its bench (ConfigError naming file and field)."""
    task = validate(GraspTask, read_yaml(path), path)
    cell_path = (path.parent / task.cell).resolve()
    return ResolvedGraspTask(path, task, load_ssg_cell(cell_path), cell_path)
