"""A designed scoop plate (thesis ch. 7): which cells of the plate keep material, and how stiff
each region of it is, as the simulation mounts it on the SSG.

Plate frame S (``planners.contact_grid``): x across the width, y from the hinge to the tip, m.
The plate is cut into cells of ``element_size_m``; row j of ``kept_rows`` is the cells at
y ∈ [j·h, (j+1)·h), character i the cell at x ∈ [i·h, (i+1)·h) ('1' kept). The plate between its
hinge strip and its wedge tip is divided into ``tile_rows`` × ``tile_cols`` tiles, each with the
stiffness (N/m) a normal load at its centre meets in the finite-element model of the design:
the simulation gives each tile that contact stiffness, so material removed is compliance gained.
"""

from __future__ import annotations

from typing import Annotated

import numpy as np
from pydantic import Field

from scoopcell.planners.specs import PositiveFloat, StrictModel


class ScoopPlateDesign(StrictModel):
    """The design of a scoop plate: kept cells and tile stiffnesses (units in the names)."""

    name: Annotated[str, Field(pattern=r"^[a-z0-9_]+$")] = "designed"
    element_size_m: PositiveFloat
    kept_rows: Annotated[list[Annotated[str, Field(pattern=r"^[01]+$")]], Field(min_length=1)]
    tile_rows: Annotated[int, Field(ge=1, le=20)] = 4
    tile_cols: Annotated[int, Field(ge=1, le=20)] = 3
    tile_stiffness_n_m: list[list[Annotated[float, Field(ge=0.0)]]]  # (tile_rows, tile_cols); 0: no material
    hinge_strip_m: Annotated[float, Field(ge=0.0)] = 0.004  # fixed to the hinge: part of the rigid carrier
    tip_length_m: Annotated[float, Field(ge=0.0)] = 0.02  # the wedge: part of the rigid carrier

    def kept(self) -> np.ndarray:
        """(ny, nx) bool: the kept cells."""
        widths = {len(r) for r in self.kept_rows}
        if len(widths) != 1:
            raise ValueError("kept_rows must all have the same length")
        return np.array([[ch == "1" for ch in row] for row in self.kept_rows])

    def tile_bounds_m(
        self, plate_length_m: float, plate_width_m: float
    ) -> list[tuple[int, int, float, float, float, float]]:
        """(tile row, tile col, x0, x1, y0, y1) of each tile, frame S (m)."""
        ys = np.linspace(self.hinge_strip_m, plate_length_m - self.tip_length_m, self.tile_rows + 1)
        xs = np.linspace(0.0, plate_width_m, self.tile_cols + 1)
        return [
            (r, c, float(xs[c]), float(xs[c + 1]), float(ys[r]), float(ys[r + 1]))
            for r in range(self.tile_rows)
            for c in range(self.tile_cols)
        ]


def merged_boxes(
    kept: np.ndarray, element_size_m: float, y0_m: float, y1_m: float, x0_m: float = 0.0, x1_m: float = np.inf
) -> list[tuple[float, float, float, float]]:
    """The kept cells whose centres lie in [x0, x1) × [y0, y1) as few rectangles (x0, x1, y0, y1),
    frame S (m): each row's runs of kept cells, merged with the same run in the rows above."""
    h = element_size_m
    ny, nx = kept.shape
    centres_x = (np.arange(nx) + 0.5) * h
    centres_y = (np.arange(ny) + 0.5) * h
    cols = (centres_x >= x0_m) & (centres_x < x1_m)
    open_runs: dict[tuple[int, int], int] = {}  # (i0, i1) -> first row
    boxes: list[tuple[float, float, float, float]] = []
    for j in range(ny + 1):
        runs: set[tuple[int, int]] = set()
        if j < ny and y0_m <= centres_y[j] < y1_m:
            row = kept[j] & cols
            i = 0
            while i < nx:
                if row[i]:
                    start = i
                    while i < nx and row[i]:
                        i += 1
                    runs.add((start, i))
                else:
                    i += 1
        for run in [r for r in open_runs if r not in runs]:
            boxes.append((run[0] * h, run[1] * h, open_runs.pop(run) * h, j * h))
        for run in runs - open_runs.keys():
            open_runs[run] = j
    return boxes
