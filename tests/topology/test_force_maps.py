"""The force-map analysis: blobs, DTW, K-medoids against brute force, k by Calinski–Harabasz."""

from __future__ import annotations

import itertools

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scoopcell.planners.contact_grid import ForceGrid
from scoopcell.planners.topology.force_maps import (
    blob_series,
    blobs,
    cluster_regions,
    cluster_trials,
    dtw_matrix,
    k_medoids,
    load_case,
)

GRID = ForceGrid()  # 9 rows (y) × 7 cols (x) over 70 × 101 mm


def _two_blob_map() -> np.ndarray:
    m = np.zeros((9, 7))
    m[6:8, 3] = 4.0  # near the tip, mid-width: 2 cells
    m[1, 0:2] = 3.0  # near the hinge, at the left edge
    return m


def test_two_known_blobs_are_found_where_they_are() -> None:
    """A map with two separate loaded regions gives two blobs at those regions, larger first."""
    found = blobs(_two_blob_map(), GRID, threshold_n=1.0)
    assert len(found) == 2
    tip, hinge = found
    cell_w, cell_l = GRID.width_m / 7, GRID.length_m / 9
    assert tip.centre_x_m == pytest.approx(3.5 * cell_w, abs=0.3 * cell_w)
    assert tip.centre_y_m == pytest.approx(7.0 * cell_l, abs=0.3 * cell_l)
    assert hinge.centre_y_m == pytest.approx(1.5 * cell_l, abs=0.3 * cell_l)
    assert hinge.centre_x_m < 2 * cell_w
    assert tip.force_n == pytest.approx(8.0)
    assert tip.x0_m < tip.centre_x_m < tip.x1_m and tip.y0_m < tip.centre_y_m < tip.y1_m


def test_threshold_above_every_force_gives_no_blob() -> None:
    """Forces all below the finger threshold: nothing is the object's."""
    assert blobs(_two_blob_map(), GRID, threshold_n=5.0) == []
    assert blob_series(np.stack([_two_blob_map()] * 3), GRID, threshold_n=5.0).shape == (0, 8)


def test_dtw_prefers_a_time_shifted_copy_to_another_series() -> None:
    """DTW of a series with its time-shifted copy is smaller than with a different series."""
    t = np.linspace(0, 1, 40)
    a = np.zeros((40, 8))
    a[:, 0], a[:, 1] = 0.035 + 0.01 * np.sin(6 * t), 0.02 + 0.05 * t
    shifted = np.vstack([np.repeat(a[:1], 5, axis=0), a[:-5]])
    other = a.copy()
    other[:, 0] = 0.035 - 0.02 * np.cos(9 * t)
    D = dtw_matrix([a, shifted, other])
    assert D[0, 1] < D[0, 2]
    assert np.allclose(D, D.T) and np.allclose(np.diag(D), 0.0)


def _brute_force_cost(D: np.ndarray, k: int) -> float:
    return min(float(D[:, list(c)].min(axis=1).sum()) for c in itertools.combinations(range(len(D)), k))


def _swap_optimal(D: np.ndarray, meds: np.ndarray, cost: float) -> bool:
    """Whether no single medoid/non-medoid exchange lowers the total distance (brute force)."""
    for slot in range(len(meds)):
        for c in set(range(len(D))) - set(meds.tolist()):
            trial = meds.copy()
            trial[slot] = c
            if float(D[:, trial].min(axis=1).sum()) < cost - 1e-9:
                return False
    return True


@settings(max_examples=60, deadline=None)
@given(st.integers(6, 10), st.integers(2, 3), st.integers(0, 10_000))
def test_k_medoids_reaches_a_swap_optimum_never_below_the_brute_force_one(n: int, k: int, seed: int) -> None:
    """PAM is a local search: on any small random set its medoids are distinct, no single swap
    improves them (checked by brute force over every swap), and its total is never below the
    brute-force optimum's (it is a real assignment)."""
    pts = np.random.default_rng(seed).normal(size=(n, 2))
    D = np.linalg.norm(pts[:, None] - pts[None], axis=2)
    meds, labels, cost = k_medoids(D, k, seed)
    assert len(set(meds.tolist())) == k
    assert cost == pytest.approx(float(D[:, meds].min(axis=1).sum()))
    assert np.array_equal(labels, np.argmin(D[:, meds], axis=1))
    assert _swap_optimal(D, meds, cost)
    assert cost >= _brute_force_cost(D, k) - 1e-9


def test_k_medoids_with_restarts_finds_the_brute_force_optimum_almost_always() -> None:
    """Over 200 seeded random sets (6–10 points, k 2–3) BUILD, SWAP and the restarts reach the
    brute-force optimum in at least 97 % of them (SWAP alone from BUILD can stop in a local
    optimum; the restarts are there for that)."""
    hits = 0
    for seed in range(200):
        rng = np.random.default_rng(seed)
        n, k = int(rng.integers(6, 11)), int(rng.integers(2, 4))
        pts = rng.normal(size=(n, 2))
        D = np.linalg.norm(pts[:, None] - pts[None], axis=2)
        hits += abs(k_medoids(D, k, seed)[2] - _brute_force_cost(D, k)) < 1e-9
    assert hits >= 194, f"optimum reached in {hits}/200"


def _group_series(rng: np.random.Generator, x_m: float, y_m: float, n: int) -> list[np.ndarray]:
    out = []
    for _ in range(n):
        T = int(rng.integers(15, 30))
        s = np.zeros((T, 8))
        s[:, 0] = x_m + rng.normal(0, 0.002, T)
        s[:, 1] = np.linspace(0.01, y_m, T) + rng.normal(0, 0.002, T)
        s[:, 3:7] = s[:, [0, 0, 1, 1]] + np.array([-0.005, 0.005, -0.005, 0.005])
        s[:, 7] = 2.0
        out.append(s)
    return out


def test_two_separated_groups_are_found_and_ch_picks_two() -> None:
    """Blob series of two kinds (settling mid-plate vs slipping to an edge) form two clusters,
    k = 2 by Calinski–Harabasz, and their steady regions are where they settled."""
    rng = np.random.default_rng(4)
    series = _group_series(rng, 0.035, 0.07, 8) + _group_series(rng, 0.008, 0.02, 6)
    analysis = cluster_trials(series)
    assert analysis.k == 2
    assert max(analysis.ch_scores, key=lambda k: analysis.ch_scores[k]) == 2
    assert len(set(analysis.labels[:8])) == 1 and len(set(analysis.labels[8:])) == 1
    assert analysis.labels[0] != analysis.labels[8]
    regions = cluster_regions(series, analysis)
    assert regions[0].members == 8 and regions[0].centre_x_m == pytest.approx(0.035, abs=0.003)
    assert regions[1].centre_x_m == pytest.approx(0.008, abs=0.003)
    case = load_case(regions[:1], regions[1:])
    assert case.loads[0][1] == pytest.approx(2.0)
    assert case.fixed[0].x0_m < 0.008 < case.fixed[0].x1_m
