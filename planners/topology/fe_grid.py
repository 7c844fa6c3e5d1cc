"""A structured grid of square (2D) or cubic (3D) linear elasticity elements, the finite-element
model that SIMP optimises (thesis ch. 7.2.3).

Frames and numbering: the grid's origin is the corner of element (0, 0[, 0]); x, y[, z] grow with
the element indices i, j[, k]. Element e = i + nx·(j + ny·k); node n = i + (nx+1)·(j + (ny+1)·k);
node n's degrees of freedom are dim·n + d (d = 0 for x, 1 for y, 2 for z). An element's nodes are
its corners in binary order, x fastest: (0,0), (1,0), (0,1), (1,1) in 2D. Units: metres for the
element size, pascal for Young's modulus, newton for forces, so compliance is in joule.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass
from functools import cached_property

import numpy as np


@dataclass(frozen=True)
class ElementGrid:
    """A box of ``shape_el`` elements of edge ``element_size_m`` (2 or 3 entries in shape_el)."""

    shape_el: tuple[int, ...]
    element_size_m: float = 1.0

    def __post_init__(self) -> None:
        if len(self.shape_el) not in (2, 3) or min(self.shape_el) < 1:
            raise ValueError(f"shape_el must be 2 or 3 positive counts, got {self.shape_el}")
        if self.element_size_m <= 0:
            raise ValueError(f"element_size_m must be positive, got {self.element_size_m}")

    @property
    def dim(self) -> int:
        """2 or 3."""
        return len(self.shape_el)

    @property
    def n_elements(self) -> int:
        """Number of elements."""
        return int(np.prod(self.shape_el))

    @property
    def node_shape(self) -> tuple[int, ...]:
        """Nodes along each axis."""
        return tuple(n + 1 for n in self.shape_el)

    @property
    def n_dofs(self) -> int:
        """Degrees of freedom (dim per node)."""
        return self.dim * int(np.prod(self.node_shape))

    def node_index(self, *ijk: np.ndarray | int) -> np.ndarray:
        """Node number of the node at integer indices (i, j[, k])."""
        index = np.zeros(np.broadcast(*ijk).shape, dtype=np.int64)
        stride = 1
        for axis, value in enumerate(ijk):
            index = index + np.asarray(value, dtype=np.int64) * stride
            stride *= self.node_shape[axis]
        return index

    def dofs_of_nodes(self, nodes: np.ndarray, axis: int) -> np.ndarray:
        """The degree of freedom along ``axis`` (0 x, 1 y, 2 z) of each node."""
        return np.asarray(nodes, dtype=np.int64).ravel() * self.dim + axis

    @cached_property
    def element_indices(self) -> np.ndarray:
        """(n_elements, dim) integer indices of each element, in element order."""
        grids = np.meshgrid(*[np.arange(n) for n in self.shape_el], indexing="ij")
        return np.stack([g.ravel(order="F") for g in grids], axis=1)

    @cached_property
    def element_dofs(self) -> np.ndarray:
        """(n_elements, dim·2^dim) degrees of freedom of each element, in the element's node order."""
        corners = [c[::-1] for c in itertools.product((0, 1), repeat=self.dim)]
        ids = self.element_indices
        nodes = np.stack(
            [self.node_index(*(ids[:, a] + c[a] for a in range(self.dim))) for c in corners], axis=1
        )
        return np.asarray((nodes[:, :, None] * self.dim + np.arange(self.dim)).reshape(len(ids), -1))

    @cached_property
    def element_centres_m(self) -> np.ndarray:
        """(n_elements, dim) centre of each element in the grid frame, metres."""
        return np.asarray((self.element_indices + 0.5) * self.element_size_m)

    def node_positions_m(self) -> np.ndarray:
        """(n_nodes, dim) position of each node in the grid frame, metres."""
        grids = np.meshgrid(*[np.arange(n) for n in self.node_shape], indexing="ij")
        return np.asarray(np.stack([g.ravel(order="F") for g in grids], axis=1) * self.element_size_m)


def _elasticity_matrix(dim: int, youngs_modulus_pa: float, poisson_ratio: float) -> np.ndarray:
    """Voigt elasticity matrix: plane stress in 2D, isotropic in 3D."""
    E, nu = youngs_modulus_pa, poisson_ratio
    if dim == 2:
        return np.asarray(E / (1 - nu**2) * np.array([[1, nu, 0], [nu, 1, 0], [0, 0, (1 - nu) / 2]]))
    lam, mu = E * nu / ((1 + nu) * (1 - 2 * nu)), E / (2 * (1 + nu))
    D = np.zeros((6, 6))
    D[:3, :3] = lam
    D[:3, :3] += 2 * mu * np.eye(3)
    D[3:, 3:] = mu * np.eye(3)
    return D


def _strain_displacement(dim: int, dN_dx: np.ndarray) -> np.ndarray:
    """Voigt B matrix from the shape functions' gradients (n_nodes, dim)."""
    n = dN_dx.shape[0]
    pairs = [(0, 1)] if dim == 2 else [(1, 2), (0, 2), (0, 1)]
    B = np.zeros((dim + len(pairs), dim * n))
    for a in range(dim):
        B[a, a::dim] = dN_dx[:, a]
    for row, (a, b) in enumerate(pairs, start=dim):
        B[row, a::dim] = dN_dx[:, b]
        B[row, b::dim] = dN_dx[:, a]
    return B


def element_stiffness(
    dim: int, element_size_m: float, youngs_modulus_pa: float, poisson_ratio: float, thickness_m: float = 1.0
) -> np.ndarray:
    """Stiffness matrix (N/m) of one bilinear square / trilinear cube element by 2-point Gauss
    quadrature, in the grid's node and dof order; ``thickness_m`` scales the 2D (plane-stress) one."""
    signs = np.array([c[::-1] for c in itertools.product((-1.0, 1.0), repeat=dim)])
    D = _elasticity_matrix(dim, youngs_modulus_pa, poisson_ratio)
    half = element_size_m / 2
    K = np.zeros((dim * len(signs), dim * len(signs)))
    for xi in itertools.product((-1 / np.sqrt(3), 1 / np.sqrt(3)), repeat=dim):
        factors = (1 + signs * np.asarray(xi)) / 2  # (n_nodes, dim)
        dN = np.empty_like(factors)
        for a in range(dim):
            others = np.prod(np.delete(factors, a, axis=1), axis=1)
            dN[:, a] = signs[:, a] / 2 * others / half
        B = _strain_displacement(dim, dN)
        K += B.T @ D @ B * half**dim
    return K * (thickness_m if dim == 2 else 1.0)
