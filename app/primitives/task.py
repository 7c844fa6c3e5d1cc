"""Primitives task files (``kind: primitives`` under ``config/tasks/``): the bench, the fitted
models and which object model to use, where run folders go, the seed and a time limit; and
the lines of an order as ``start`` carries them."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field

from scoopcell.planners.specs import StrictModel

MAX_ORDER_LINES = 50


class PrimitivesTask(StrictModel):
    """A served primitives task (see ``config/tasks/primitives_grasp.yaml``)."""

    kind: Literal["primitives"]
    cell: str  # relative to the file
    models: str = "runs/primitives/models"  # scoopcell primitives fit's folder, from the working directory
    approach: Literal["bbox", "shape"] = "bbox"
    runs_dir: str = "runs"
    seed: Annotated[int, Field(ge=0)] = 0
    time_limit_s: Annotated[float, Field(gt=0.0)] = 600.0


class PrimitiveLineConfig(StrictModel):
    """One line: the object (a name for the log; the camera finds it) and, optionally, which of
    its class's primitives (default: the one fitted on most demonstrations)."""

    object: Annotated[str, Field(pattern=r"^[A-Za-z0-9_\-]{1,64}$")]
    primitive: Annotated[int, Field(ge=0, le=20)] | None = None


class PrimitivesOrderConfig(StrictModel):
    """The ``start`` payload of a primitives service."""

    order: Annotated[list[PrimitiveLineConfig], Field(min_length=1, max_length=MAX_ORDER_LINES)]
