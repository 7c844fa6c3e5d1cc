"""Voxel grids on disk: an (n, n, n) occupancy grid as a bit-packed ``.npy`` (4 KiB for 32³),
written atomically (a campaign's grids are read back to train the selection CNN)."""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np


def save_voxels(path: Path, grid: np.ndarray) -> None:
    """Write ``grid`` (any shape, nonzero = occupied) to ``path``."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp.npy")
    np.save(tmp, np.packbits(np.asarray(grid) != 0))
    os.replace(tmp, path)


def load_voxels(path: Path, n: int = 32) -> np.ndarray:
    """A grid ``save_voxels`` wrote, as (n, n, n) float32."""
    return np.unpackbits(np.load(path))[: n**3].reshape(n, n, n).astype(np.float32)
