"""The scoop plate as a SIMP problem (thesis ch. 7.2.3) and the optimised design as a mesh.

Scoop-plate frame S: origin at the hinge edge's corner on the plate's underside, x across the
plate's width (0 … width_m), y along its length from the hinge (0) to the tip (length_m), z out of
the face the object rests on. The plate is a 3D grid of cubes whose design is the same through
the thickness (each column one design cell: the optimisation cuts holes, it does not pocket).
Loads press on the top face (−z) over the success clusters' regions; the hinge edge and the
failure clusters' regions are fixed on the underside (the thesis "set the areas of these
distributions as fixed parts"). The cells under loads and supports stay solid: a contact region
the optimiser emptied would carry nothing.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import trimesh

from scoopcell.planners.grippers.scoop_plate_design import ScoopPlateDesign
from scoopcell.planners.topology.fe_grid import ElementGrid
from scoopcell.planners.topology.simp import ComplianceModel, ComplianceProblem

ABS_YOUNGS_MODULUS_PA = 3.2e9
ABS_POISSON_RATIO = 0.35


@dataclass(frozen=True)
class PlateRegion:
    """A rectangle on the plate, frame S, metres."""

    x0_m: float
    x1_m: float
    y0_m: float
    y1_m: float

    def contains(self, xy_m: np.ndarray) -> np.ndarray:
        """Which of the (n, 2) points lie inside (edges included)."""
        x, y = xy_m[:, 0], xy_m[:, 1]
        return np.asarray((x >= self.x0_m) & (x <= self.x1_m) & (y >= self.y0_m) & (y <= self.y1_m))


@dataclass(frozen=True)
class PlateLoadCase:
    """What the analysis of the force maps asks of the plate: total forces (N, pressing into the
    plate) over regions, and regions held fixed. The hinge edge is always fixed."""

    loads: tuple[tuple[PlateRegion, float], ...]
    fixed: tuple[PlateRegion, ...] = ()
    hinge_depth_m: float = 0.004  # the strip along y = 0 held by the hinge


@dataclass(frozen=True)
class ScoopPlate:
    """The plate's size (m), its mesh (cubes of element_size_m) and its material (ABS)."""

    width_m: float = 0.070
    length_m: float = 0.101
    thickness_m: float = 0.004
    element_size_m: float = 0.002
    keep_tip_m: float = 0.02  # the wedge the scoop slides under food with stays whole
    keep_rim_m: float = 0.002  # and a rim along the plate's sides, so its outline stays
    youngs_modulus_pa: float = ABS_YOUNGS_MODULUS_PA
    poisson_ratio: float = ABS_POISSON_RATIO
    shape_el: tuple[int, int, int] = field(init=False)

    def __post_init__(self) -> None:
        counts = [
            max(1, round(v / self.element_size_m)) for v in (self.width_m, self.length_m, self.thickness_m)
        ]
        object.__setattr__(self, "shape_el", (counts[0], counts[1], counts[2]))

    @property
    def design_grid(self) -> ElementGrid:
        """The plate's columns (x across, y along)."""
        return ElementGrid(self.shape_el[:2], self.element_size_m)

    @property
    def grid(self) -> ElementGrid:
        """The plate's elements."""
        return ElementGrid(self.shape_el, self.element_size_m)


def _region_nodes(plate: ScoopPlate, region: PlateRegion, layer: int) -> np.ndarray:
    """Nodes of a node layer (0 underside, nz top) whose xy lie in the region (at least the nearest one)."""
    nx, ny, _ = plate.shape_el
    i, j = np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), indexing="ij")
    xy = np.stack([i.ravel(), j.ravel()], axis=1) * plate.element_size_m
    inside = region.contains(xy)
    if not inside.any():
        centre = np.array([(region.x0_m + region.x1_m) / 2, (region.y0_m + region.y1_m) / 2])
        inside = np.arange(len(xy)) == np.argmin(np.linalg.norm(xy - centre, axis=1))
    return plate.grid.node_index(i.ravel()[inside], j.ravel()[inside], layer)


def _region_cells(plate: ScoopPlate, region: PlateRegion) -> np.ndarray:
    """Design cells whose footprint overlaps the region."""
    h = plate.element_size_m
    lo = plate.design_grid.element_indices * h
    return np.asarray(
        (lo[:, 0] + h > region.x0_m)
        & (lo[:, 0] < region.x1_m)
        & (lo[:, 1] + h > region.y0_m)
        & (lo[:, 1] < region.y1_m)
    )


def scoop_plate_problem(plate: ScoopPlate, load_case: PlateLoadCase) -> ComplianceProblem:
    """The plate under the load case as a :class:`ComplianceProblem` (forces N, ABS)."""
    grid, design = plate.grid, plate.design_grid
    nz = plate.shape_el[2]
    forces = np.zeros(grid.n_dofs)
    solid = np.zeros(design.n_elements, bool)
    for region, force_n in load_case.loads:
        nodes = _region_nodes(plate, region, nz)
        forces[grid.dofs_of_nodes(nodes, 2)] -= force_n / len(nodes)
        solid |= _region_cells(plate, region)
    hinge = PlateRegion(0.0, plate.width_m, 0.0, load_case.hinge_depth_m)
    fixed_nodes = [_region_nodes(plate, hinge, layer) for layer in range(nz + 1)]
    fixed_nodes += [_region_nodes(plate, region, 0) for region in load_case.fixed]
    kept = (
        PlateRegion(0.0, plate.width_m, plate.length_m - plate.keep_tip_m, plate.length_m),
        PlateRegion(0.0, plate.keep_rim_m, 0.0, plate.length_m),
        PlateRegion(plate.width_m - plate.keep_rim_m, plate.width_m, 0.0, plate.length_m),
    )
    for region in (hinge, *load_case.fixed, *kept):  # a zero-width region covers no cell
        solid |= _region_cells(plate, region)
    nodes = np.unique(np.concatenate(fixed_nodes))
    fixed = np.concatenate([grid.dofs_of_nodes(nodes, axis) for axis in range(3)])
    columns = np.arange(grid.n_elements) % design.n_elements
    return ComplianceProblem(
        grid=grid,
        forces_n=forces,
        fixed_dofs=fixed,
        youngs_modulus_pa=plate.youngs_modulus_pa,
        poisson_ratio=plate.poisson_ratio,
        design_grid=design,
        column_of_element=columns,
        solid_design=solid,
    )


def kept_cells(density_grid: np.ndarray, level: float = 0.5) -> np.ndarray:
    """(ny, nx) bool: the cells at or above ``level``, with every pair of kept cells that touch only
    at a corner joined by filling the denser of the two empty cells beside them (a corner-only
    contact is a non-manifold edge: the STL would not be watertight)."""
    d = np.asarray(density_grid, dtype=float)
    kept = d >= level
    while True:
        a, b, c, e = kept[:-1, :-1], kept[:-1, 1:], kept[1:, :-1], kept[1:, 1:]
        main = a & e & ~b & ~c  # kept on the main diagonal of a 2 × 2 block only
        anti = b & c & ~a & ~e
        if not (main.any() or anti.any()):
            return kept
        j, i = np.argwhere(main | anti)[0]
        options = [(j, i + 1), (j + 1, i)] if main[j, i] else [(j, i), (j + 1, i + 1)]
        kept[max(options, key=lambda o: d[o])] = True


def design_mesh(plate: ScoopPlate, density: np.ndarray, level: float = 0.5) -> trimesh.Trimesh:
    """The plate as built from the design: the union (manifold3d) of the :func:`kept_cells`, each a box of one cell × the plate's thickness, in frame S (metres). A
    closed mesh whose volume is exactly the kept cells' (a marching-cubes iso-surface of the
    cell-centred densities cut the corners of every one- or two-cell member: 9 % of the volume
    on a coarse plate)."""
    nx, ny, _ = plate.shape_el
    h, t = plate.element_size_m, plate.thickness_m
    kept = kept_cells(np.asarray(density, dtype=float).reshape(ny, nx), level)  # design cell = i + nx·j
    if not kept.any():
        raise ValueError("the design keeps no material at this level")
    boxes = [
        trimesh.creation.box(
            extents=(h, h, t),
            transform=trimesh.transformations.translation_matrix(((i + 0.5) * h, (j + 0.5) * h, t / 2)),
        )
        for j, i in zip(*np.nonzero(kept), strict=True)
    ]
    union: trimesh.Trimesh = trimesh.boolean.union(boxes, engine="manifold")
    return union


def tile_stiffness_n_m(
    plate: ScoopPlate, kept: np.ndarray, design: ScoopPlateDesign, hinge_depth_m: float = 0.004
) -> list[list[float]]:
    """Each tile's stiffness (N/m): a 1 N load spread over the kept top-face nodes of the tile,
    the plate of the kept cells (the rest at 1e-9 of the modulus) held at its hinge strip only;
    1 / the loaded nodes' mean deflection. 0 for a tile with no kept cell."""
    nx, ny, nz = plate.shape_el
    hinge = PlateLoadCase(loads=(), hinge_depth_m=hinge_depth_m)
    problem = scoop_plate_problem(plate, hinge)
    model = ComplianceModel(problem)
    cells = np.asarray(kept, bool).reshape(-1)  # design cell = i + nx·j
    scale = np.where(cells, 1.0, 1e-9)[problem.columns()]
    solve = model.solver(scale)
    grid = plate.grid
    out = [[0.0] * design.tile_cols for _ in range(design.tile_rows)]
    h = plate.element_size_m
    ii, jj = np.meshgrid(np.arange(nx + 1), np.arange(ny + 1), indexing="ij")
    i, j = ii.ravel(), jj.ravel()
    # a node carries load if a kept cell touches it (the same for every tile: found once)
    touching = np.zeros(len(i), bool)
    for di in (0, -1):
        for dj in (0, -1):
            ci, cj = i + di, j + dj
            valid = (ci >= 0) & (ci < nx) & (cj >= 0) & (cj < ny)
            touching[valid] |= cells[(ci + nx * cj)[valid]]
    for r, c, x0, x1, y0, y1 in design.tile_bounds_m(plate.length_m, plate.width_m):
        inside = (i * h >= x0) & (i * h <= x1) & (j * h >= y0) & (j * h <= y1)
        nodes = grid.node_index(i[inside & touching], j[inside & touching], nz)
        if len(nodes) == 0:
            continue
        forces = np.zeros(grid.n_dofs)
        dofs = grid.dofs_of_nodes(nodes, 2)
        forces[dofs] = -1.0 / len(nodes)
        u = solve(forces)
        out[r][c] = float(1.0 / max(-u[dofs].mean(), 1e-15))
    return out


def plate_design(
    plate: ScoopPlate, density: np.ndarray, name: str, tiles: tuple[int, int] = (4, 3)
) -> ScoopPlateDesign:
    """The design a simulation mounts: the :func:`kept_cells` of the densities and each tile's
    finite-element stiffness (a solid plate for ``density`` all ones: the original scoop)."""
    nx, ny, _ = plate.shape_el
    kept = kept_cells(np.asarray(density, dtype=float).reshape(ny, nx))
    draft = ScoopPlateDesign(
        name=name,
        element_size_m=plate.element_size_m,
        kept_rows=["".join("1" if v else "0" for v in row) for row in kept],
        tile_rows=tiles[0],
        tile_cols=tiles[1],
        tile_stiffness_n_m=[[0.0] * tiles[1] for _ in range(tiles[0])],
        tip_length_m=plate.keep_tip_m,
    )
    return draft.model_copy(update={"tile_stiffness_n_m": tile_stiffness_n_m(plate, kept, draft)})
