"""The SoftHand bench file (simulated only: no SoftHand driver is built)."""

from __future__ import annotations

from pathlib import Path
from typing import Literal

from scoopcell.app.config.loading import read_yaml, validate
from scoopcell.planners.scoop_design.bench_spec import SoftHandCellSpec


class SoftHandCellFile(SoftHandCellSpec):
    """A SoftHand bench file: the bench's physical description (``SoftHandCellSpec``)."""

    kind: Literal["scoop_design"]


def load_softhand_cell(path: Path) -> SoftHandCellFile:
    """Load and validate a SoftHand bench file."""
    return validate(SoftHandCellFile, read_yaml(path), path)
