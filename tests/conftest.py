"""Shared fixtures: the default cell and items, and fresh simulated cells."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Iterator
from pathlib import Path

import pytest

from scoopcell.app.config.loading import load_cell, load_items
from scoopcell.planners.tray.cell_spec import CellSpec, ItemCatalogue
from scoopcell.sim_cell.tray.cell import SimCell, build_sim_cell
from tests.leak_guard import _no_leaks, pytest_configure, pytest_sessionfinish, pytest_unconfigure

ROOT = Path(__file__).resolve().parents[1]
CELL_FILE = ROOT / "config" / "cells" / "dsg_ur5.yaml"
ITEMS_FILE = ROOT / "config" / "items" / "food.yaml"
__all__ = ["_no_leaks", "pytest_configure", "pytest_sessionfinish", "pytest_unconfigure"]


@pytest.fixture(scope="session")
def cell() -> CellSpec:
    return load_cell(CELL_FILE)


@pytest.fixture(scope="session")
def items() -> ItemCatalogue:
    return load_items(ITEMS_FILE)


@pytest.fixture()
def sim(cell: CellSpec, items: ItemCatalogue, tmp_path: Path) -> Iterator[SimCell]:
    s = build_sim_cell(cell, items, seed=0, cache_dir=tmp_path / "models")
    yield s
    s.close()


def run_cli(*args: str, timeout_s: float = 120.0) -> subprocess.CompletedProcess[str]:
    """Run ``scoopcell ARGS`` in a fresh interpreter from the project root, capturing output."""
    return subprocess.run(
        [sys.executable, "-m", "scoopcell.app.cli", *args],
        cwd=ROOT,
        capture_output=True,
        text=True,
        timeout=timeout_s,
    )
