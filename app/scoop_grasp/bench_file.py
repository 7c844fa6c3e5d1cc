"""The SSG bench file: the bench's spec plus its zenoh transport (and, on a real bench, its drivers)."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

from pydantic import Field

from scoopcell.app.config.devices import DevicesConfig
from scoopcell.app.config.loading import read_yaml, validate
from scoopcell.devices.zenoh_config import ZenohSettings
from scoopcell.planners.scoop_grasp.bench_spec import SsgCellSpec


class SsgCellFile(SsgCellSpec):
    """An SSG bench file: the bench's physical description plus its zenoh settings and, on a
    real bench, its drivers (``devices:``, served by ``scoopcell device``)."""

    kind: Literal["scoop_grasp"]
    cell_id: Annotated[str, Field(pattern=r"^[A-Za-z0-9_\-]+$")] = "ssg1"
    zenoh: ZenohSettings = ZenohSettings()
    devices: DevicesConfig = DevicesConfig()


def load_ssg_cell(path: Path) -> SsgCellFile:
    """Load and validate a Soft ScoopGripper bench file."""
    return validate(SsgCellFile, read_yaml(path), path)
