"""SIMP: the MBB beam against pyMOTO, the scoop plate's design and its STL."""

from __future__ import annotations

import warnings

import numpy as np
import pytest
import trimesh

from scoopcell.planners.topology.fe_grid import ElementGrid, element_stiffness
from scoopcell.planners.topology.scoop_plate import (
    PlateLoadCase,
    PlateRegion,
    ScoopPlate,
    design_mesh,
    kept_cells,
    scoop_plate_problem,
)
from scoopcell.planners.topology.simp import (
    ComplianceModel,
    SimpSettings,
    density_filter,
    mbb_beam,
    optimise_compliance,
)


def test_mbb_beam_matches_pymoto_within_one_percent() -> None:
    """The classic MBB beam (60 × 20, V* 0.5, p 3, r 1.5): our compliance equals pyMOTO's."""
    from tests.peers.pymoto_mbb import pymoto_mbb_compliance

    ours = optimise_compliance(mbb_beam(60, 20), SimpSettings())
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # pyMOTO's solver warns about the CSC conversion
        peer, peer_density = pymoto_mbb_compliance()
    assert abs(ours.compliance_j - peer) / peer < 0.01
    assert ours.volume_fraction == pytest.approx(0.5, abs=1e-3)
    # the same structure, not only the same number: most elements agree on solid or void
    agree = ((ours.density > 0.5) == (peer_density > 0.5)).mean()
    assert agree > 0.9


def test_element_stiffness_is_symmetric_with_rigid_modes() -> None:
    """A free element has 3 (2D) / 6 (3D) zero-energy modes and no others."""
    for dim, modes in ((2, 3), (3, 6)):
        K = element_stiffness(dim, 0.002, 3.2e9, 0.35)
        assert np.allclose(K, K.T)
        eig = np.linalg.eigvalsh(K)
        assert (np.abs(eig) < 1e-6 * eig.max()).sum() == modes


def test_cantilever_tip_deflection_matches_beam_theory() -> None:
    """A solid 3D cantilever under a tip load deflects as Euler-Bernoulli says (within 10 %)."""
    grid = ElementGrid((40, 4, 4), 0.005)  # 0.2 m × 0.02 m × 0.02 m
    nodes = grid.node_positions_m()
    forces = np.zeros(grid.n_dofs)
    tip = np.flatnonzero(np.isclose(nodes[:, 0], 0.2))
    forces[tip * 3 + 2] = -100.0 / len(tip)
    root = np.flatnonzero(np.isclose(nodes[:, 0], 0.0))
    from scoopcell.planners.topology.simp import ComplianceProblem

    problem = ComplianceProblem(grid, forces, np.concatenate([root * 3 + a for a in range(3)]), 2e11, 0.3)
    u = ComplianceModel(problem).displacements_m(np.ones(grid.n_elements))
    expected = 100.0 * 0.2**3 / (3 * 2e11 * 0.02**4 / 12)
    assert abs(u[tip * 3 + 2].mean()) == pytest.approx(expected, rel=0.1)


def test_density_filter_rows_are_cone_weights() -> None:
    """Interior element, r = 1.5: itself 1.5, edge neighbours 0.5, corners 1.5 − √2, normalised."""
    row = density_filter(ElementGrid((5, 4)), 1.5)[7].toarray().reshape(4, 5)
    total = 1.5 + 4 * 0.5 + 4 * (1.5 - np.sqrt(2))
    assert row[1, 2] == pytest.approx(1.5 / total)
    assert row[0, 2] == pytest.approx(0.5 / total)
    assert row[0, 1] == pytest.approx((1.5 - np.sqrt(2)) / total)
    assert row.sum() == pytest.approx(1.0)


def test_kept_cells_join_corner_contacts() -> None:
    """Two cells touching at a corner are joined through the denser neighbour; others stay as they were."""
    d = np.array([[0.9, 0.3, 0.0], [0.4, 0.8, 0.0], [0.0, 0.0, 0.0]])
    kept = kept_cells(d)
    assert kept.tolist() == [[True, False, False], [True, True, False], [False, False, False]]


def _coarse_plate_design() -> tuple[ScoopPlate, np.ndarray]:
    plate = ScoopPlate(element_size_m=0.0035, thickness_m=0.0035)
    load_case = PlateLoadCase(
        loads=((PlateRegion(0.03, 0.045, 0.06, 0.075), 3.0),),
        fixed=(PlateRegion(0.0, 0.01, 0.01, 0.02), PlateRegion(0.06, 0.07, 0.01, 0.02)),
    )
    result = optimise_compliance(scoop_plate_problem(plate, load_case), SimpSettings())
    return plate, result.density


def test_scoop_plate_design_keeps_its_tip_and_meets_the_volume() -> None:
    """The optimised plate holds half the material, keeps the wedge at the tip solid and cuts holes."""
    plate, density = _coarse_plate_design()
    assert density.mean() == pytest.approx(0.5, abs=0.01)
    nx, ny, _ = plate.shape_el
    grid = density.reshape(ny, nx)
    assert np.all(grid[-round(plate.keep_tip_m / plate.element_size_m) :, :] == 1.0)
    assert (grid < 0.1).sum() > 0.2 * grid.size


def test_design_stl_is_watertight_with_the_optimised_volume(tmp_path) -> None:
    """The exported STL reads back closed; its volume is the kept cells' exactly and the optimised
    material's (the densities' sum) within 2 %."""
    plate, density = _coarse_plate_design()
    path = tmp_path / "scoop.stl"
    design_mesh(plate, density).export(path)
    mesh = trimesh.load(path)
    assert mesh.is_watertight
    cell_m3 = plate.element_size_m**2 * plate.thickness_m
    nx, ny, _ = plate.shape_el
    assert mesh.volume == pytest.approx(kept_cells(density.reshape(ny, nx)).sum() * cell_m3, rel=1e-6)
    assert mesh.volume == pytest.approx(density.sum() * cell_m3, rel=0.02)
