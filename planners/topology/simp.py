"""Minimum-compliance topology optimisation by SIMP (thesis ch. 7.2.3): element densities
ρ ∈ [0, 1], stiffness E(ρ) = E_min + ρ^p (E_0 − E_min), a density filter of radius r_min
(Bruns & Tortorelli: each element's physical density is the cone-weighted mean of its
neighbours' design densities) for a minimum length scale, and the optimality-criteria update
with a move limit and a bisection on the volume of the physical densities, to a volume fraction.
Sparse finite elements from scipy on an :class:`ElementGrid`.

The thesis used COMSOL's Helmholtz filter and MMA; the density filter and OC are the issue's
other allowed pair and the ones the published 88-line code and pyMOTO share, so the MBB beam
can be checked against a peer (``benchmarks/simp.py``).

Design columns: a 3D plate whose design is the same through its thickness (holes, not pockets)
maps each element to one design variable of a 2D design grid (``column_of_element``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np
import scipy.sparse as sp
import scipy.sparse.linalg as spla
from scipy.spatial import cKDTree

from scoopcell.planners.topology.fe_grid import ElementGrid, element_stiffness


@dataclass(frozen=True)
class SimpSettings:
    """SIMP's parameters; defaults: the thesis's (V* 0.5, ≤ 150 iterations, tolerance 1e-3)."""

    volume_fraction: float = 0.5
    penalty: float = 3.0
    filter_radius_el: float = 1.5  # in elements of the design grid
    max_iterations: int = 150
    tolerance: float = 1e-3  # stop when the largest density change of an iteration is below this
    move: float = 0.2  # OC move limit per iteration
    stiffness_floor: float = 1e-9  # E_min / E_0

    def __post_init__(self) -> None:
        if not 0 < self.volume_fraction <= 1:
            raise ValueError(f"volume_fraction must be in (0, 1], got {self.volume_fraction}")
        if self.filter_radius_el < 1 or self.max_iterations < 1 or self.tolerance <= 0:
            raise ValueError("filter_radius_el >= 1, max_iterations >= 1 and tolerance > 0 are required")


@dataclass(frozen=True)
class ComplianceProblem:
    """A linear-elastic body on a grid: forces (N, one entry per dof), fixed dofs, material, and the
    design grid its densities live on. ``solid_design`` marks design cells kept at density 1."""

    grid: ElementGrid
    forces_n: np.ndarray
    fixed_dofs: np.ndarray
    youngs_modulus_pa: float = 1.0
    poisson_ratio: float = 0.3
    thickness_m: float = 1.0  # 2D only
    design_grid: ElementGrid | None = None  # None: the FE grid itself
    column_of_element: np.ndarray | None = None  # element -> design cell; None: identity
    solid_design: np.ndarray | None = None  # bool per design cell

    @property
    def design(self) -> ElementGrid:
        """The grid the design densities live on."""
        return self.design_grid or self.grid

    def columns(self) -> np.ndarray:
        """Design cell of each element."""
        if self.column_of_element is None:
            return np.arange(self.grid.n_elements)
        return np.asarray(self.column_of_element, dtype=np.int64)


@dataclass
class SimpResult:
    """The optimised physical densities (one per design cell), the compliance (J) of the design
    at those densities, and how the iterations went."""

    density: np.ndarray
    compliance_j: float
    iterations: int
    converged: bool
    volume_fraction: float
    compliance_history_j: list[float] = field(default_factory=list)


def density_filter(grid: ElementGrid, radius_el: float) -> sp.csr_matrix:
    """Row-normalised cone filter: H_ij = max(0, r − dist(i, j)) / Σ_j H_ij, distances in elements."""
    centres = grid.element_centres_m / grid.element_size_m
    tree = cKDTree(centres)
    pairs = tree.sparse_distance_matrix(tree, max_distance=radius_el, output_type="coo_matrix")
    off = pairs.row != pairs.col  # the diagonal is added once below, whether or not scipy stored it
    weights = sp.coo_matrix(
        (radius_el - pairs.data[off], (pairs.row[off], pairs.col[off])),
        shape=(grid.n_elements, grid.n_elements),
    )
    H = (weights + radius_el * sp.identity(grid.n_elements)).tocsr()
    row_sums = np.asarray(H.sum(axis=1)).ravel()
    return sp.csr_matrix(sp.diags(1.0 / row_sums) @ H)


class ComplianceModel:
    """The assembled FE model of a problem: displacements and compliance for element moduli."""

    def __init__(self, problem: ComplianceProblem) -> None:
        self.problem = problem
        g = problem.grid
        self.KE = element_stiffness(
            g.dim, g.element_size_m, problem.youngs_modulus_pa, problem.poisson_ratio, problem.thickness_m
        )
        edofs = g.element_dofs
        self._rows = np.repeat(edofs, edofs.shape[1], axis=1).ravel()
        self._cols = np.tile(edofs, (1, edofs.shape[1])).ravel()
        self._edofs = edofs
        fixed = np.unique(np.asarray(problem.fixed_dofs, dtype=np.int64))
        self.free = np.setdiff1d(np.arange(g.n_dofs), fixed)
        self.forces_n = np.asarray(problem.forces_n, dtype=float)
        if self.forces_n.shape != (g.n_dofs,):
            raise ValueError(f"forces_n must have {g.n_dofs} entries, got {self.forces_n.shape}")

    def solver(self, modulus_scale: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
        """Nodal displacements (m) for any force vector (N, one entry per dof), the stiffness of
        each element scaled by ``modulus_scale`` (factorised once)."""
        values = (self.KE.ravel()[None, :] * modulus_scale[:, None]).ravel()
        n = self.problem.grid.n_dofs
        K = sp.coo_matrix((values, (self._rows, self._cols)), shape=(n, n)).tocsc()
        # SuperLU with the minimum-degree ordering of KᵀK's pattern: 2-3x faster than the default
        # COLAMD on these symmetric grids
        lu = spla.splu(K[self.free][:, self.free], permc_spec="MMD_AT_PLUS_A")

        def solve(forces_n: np.ndarray) -> np.ndarray:
            u = np.zeros(n)
            u[self.free] = lu.solve(np.asarray(forces_n, dtype=float)[self.free])
            return u

        return solve

    def displacements_m(self, modulus_scale: np.ndarray) -> np.ndarray:
        """Nodal displacements (m) under the problem's forces, element stiffness scaled by ``modulus_scale``."""
        return self.solver(modulus_scale)(self.forces_n)

    def element_energy(self, u: np.ndarray) -> np.ndarray:
        """uₑᵀ Kₑ uₑ of each element at unit modulus scale (J)."""
        ue = u[self._edofs]
        return np.asarray(np.einsum("ei,ij,ej->e", ue, self.KE, ue))


def _oc_update(
    x: np.ndarray,
    dc: np.ndarray,
    dv: np.ndarray,
    H: sp.csr_matrix,
    solid: np.ndarray,
    target_volume: float,
    move: float,
) -> np.ndarray:
    """Optimality-criteria step: x·sqrt(−dc/(λ·dv)) inside the move limit and [0, 1], λ found by
    bisection so that the physical densities' total (solid cells counted as 1) equals
    ``target_volume``."""
    low, high = 0.0, 1e9
    ratio = np.maximum(-dc, 0.0) / dv
    ratio = np.sqrt(ratio / max(float(ratio.max()), 1e-300))  # scale-free: λ in (0, 1e9) for any units
    while (high - low) / (high + low + 1e-30) > 1e-4:
        mid = 0.5 * (low + high)
        x_new = np.clip(x * ratio / np.sqrt(mid), np.maximum(0.0, x - move), np.minimum(1.0, x + move))
        if float(np.where(solid, 1.0, H @ x_new).sum()) > target_volume:
            low = mid
        else:
            high = mid
    return np.asarray(x_new)


def optimise_compliance(
    problem: ComplianceProblem,
    settings: SimpSettings | None = None,
    progress: Callable[[int, float, float], None] | None = None,
) -> SimpResult:
    """Minimise compliance at the volume fraction; ``progress(iteration, compliance_j, change)``
    is called after each iteration."""
    s = settings or SimpSettings()
    model = ComplianceModel(problem)
    H = density_filter(problem.design, s.filter_radius_el)
    columns = problem.columns()
    n_design = problem.design.n_elements
    solid = (
        np.zeros(n_design, bool) if problem.solid_design is None else np.asarray(problem.solid_design, bool)
    )
    x = np.full(n_design, s.volume_fraction)
    target = s.volume_fraction * n_design
    history: list[float] = []
    change, iteration = 1.0, 0
    while iteration < s.max_iterations and change >= s.tolerance:
        iteration += 1
        rho = np.where(solid, 1.0, H @ x)
        scale = s.stiffness_floor + rho**s.penalty * (1 - s.stiffness_floor)
        u = model.displacements_m(scale[columns])
        energy = np.bincount(columns, weights=model.element_energy(u), minlength=n_design)
        history.append(float((scale * energy).sum()))
        d_rho = np.where(solid, 0.0, -s.penalty * rho ** (s.penalty - 1) * (1 - s.stiffness_floor) * energy)
        dc, dv = H.T @ d_rho, H.T @ np.where(solid, 0.0, 1.0) + 1e-12
        x_new = _oc_update(x, dc, dv, H, solid, target, s.move)
        change = float(np.abs(x_new - x).max())
        x = x_new
        if progress is not None:
            progress(iteration, history[-1], change)
    rho = np.where(solid, 1.0, H @ x)
    scale = s.stiffness_floor + rho**s.penalty * (1 - s.stiffness_floor)
    u = model.displacements_m(scale[columns])
    compliance = float(model.forces_n @ u)
    return SimpResult(
        density=rho,
        compliance_j=compliance,
        iterations=iteration,
        converged=change < s.tolerance,
        volume_fraction=float(rho.mean()),
        compliance_history_j=history,
    )


def mbb_beam(nelx: int = 60, nely: int = 20) -> ComplianceProblem:
    """The classic half MBB beam: unit load down at the top-left corner, the left edge on
    symmetry rollers (x fixed), the bottom-right corner on a roller (y fixed); E 1, ν 0.3."""
    grid = ElementGrid((nelx, nely))
    forces = np.zeros(grid.n_dofs)
    forces[grid.dofs_of_nodes(grid.node_index(0, nely), 1)] = -1.0
    left = grid.dofs_of_nodes(grid.node_index(np.zeros(nely + 1, int), np.arange(nely + 1)), 0)
    corner = grid.dofs_of_nodes(grid.node_index(nelx, 0), 1)
    return ComplianceProblem(grid=grid, forces_n=forces, fixed_dofs=np.concatenate([left, corner]))
