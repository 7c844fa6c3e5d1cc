"""The MBB beam solved by pyMOTO (a test dependency), the peer our SIMP is checked against:
the same problem (half beam, 60 × 20 Q4 plane-stress elements, E 1, ν 0.3, unit load at the
top-left corner), pyMOTO's own density filter, SIMP interpolation, assembly, solver and OC."""

from __future__ import annotations

import matplotlib
import numpy as np


def _import_pymoto():  # type: ignore[no-untyped-def]
    """pyMOTO's io module calls ``matplotlib.use("TkAgg")`` at import, which fails on a headless
    machine once pyplot is loaded (our figures load it): that one call is skipped here."""
    use = matplotlib.use
    matplotlib.use = lambda *args, **kwargs: None  # type: ignore[assignment]
    try:
        import pymoto
    finally:
        matplotlib.use = use
    return pymoto


pym = _import_pymoto()


def pymoto_mbb_compliance(
    nelx: int = 60,
    nely: int = 20,
    volume_fraction: float = 0.5,
    penalty: float = 3.0,
    filter_radius_el: float = 1.5,
    max_iterations: int = 150,
    tolerance: float = 1e-3,
) -> tuple[float, np.ndarray]:
    """pyMOTO's final compliance and filtered densities (element order i + nelx·j, y up)."""
    domain = pym.VoxelDomain(nelx, nely)
    left = domain.get_dofnumber(domain.get_nodenumber(0, np.arange(nely + 1)), 0, 2)
    corner = np.atleast_1d(domain.get_dofnumber(domain.get_nodenumber(nelx, 0), 1, 2))
    forces = np.zeros(2 * domain.nnodes)
    forces[domain.get_dofnumber(domain.get_nodenumber(0, nely), 1, 2)] = -1.0
    x = pym.Signal("x", state=np.full(domain.nel, volume_fraction))
    with pym.Network() as network:
        x_filtered = pym.DensityFilter(domain, radius=filter_radius_el)(x)
        stiffness_scale = pym.MathExpression(f"1e-9 + (1 - 1e-9) * inp0^{penalty}")(x_filtered)
        K = pym.AssembleStiffness(
            domain, bc=np.concatenate([left, corner]), plane="stress", poisson_ratio=0.3
        )(stiffness_scale)
        u = pym.LinSolve()(K, forces)
        compliance = pym.EinSum("i,i->")(u, forces)
    pym.minimize_oc(
        x, compliance, function=network, maxit=max_iterations, tolx=tolerance, tolf=0.0, verbosity=0, move=0.2
    )
    return float(compliance.state), np.asarray(x_filtered.state)
