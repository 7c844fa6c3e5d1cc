"""A grid of force sensors over a rectangular plate (thesis ch. 7.2.1: 7 × 9 on the SSG's scoop).

Plate frame S: x across the plate's width (0 … width_m), y along its length from the hinge (0) to
the tip (length_m), metres. A force map is (rows, cols) newtons: rows along y, cols along x, cell
(r, c) centred at ((c + ½)·width/cols, (r + ½)·length/rows).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class ForceGrid:
    """The sensor grid on the plate: rows × cols cells over width × length (m)."""

    rows: int = 9
    cols: int = 7
    width_m: float = 0.070
    length_m: float = 0.101

    def centres_m(self) -> tuple[np.ndarray, np.ndarray]:
        """Cell centres along x (cols) and along y (rows), m."""
        xs = (np.arange(self.cols) + 0.5) * self.width_m / self.cols
        ys = (np.arange(self.rows) + 0.5) * self.length_m / self.rows
        return xs, ys

    def cell_of(self, x_m: np.ndarray, y_m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row, col) of points in frame S, clipped to the grid."""
        c = np.clip((np.asarray(x_m) / self.width_m * self.cols).astype(int), 0, self.cols - 1)
        r = np.clip((np.asarray(y_m) / self.length_m * self.rows).astype(int), 0, self.rows - 1)
        return r, c
