"""The analysis of the scoop's force maps (thesis ch. 7.2.2): per time step, the normal forces on
the sensor grid up-sampled by gridded interpolation, thresholded at the largest force a finger put
on the scoop, pixel-connected blobs, the largest kept (step 1-3); then DTW between trials on the
blobs' parameter series and K-medoids with k by Calinski–Harabasz (step 4); the clusters' steady
positions become the SIMP load case (loads at the successes', fixed regions at the failures').

Frames: the scoop-plate frame S of ``scoop_plate`` (x across the width, y from the hinge to the
tip, metres). A force map is (rows, cols) newtons: rows along y, cols along x, cell (r, c)
centred at ((c + ½)·width/cols, (r + ½)·length/rows).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import skimage.measure
from dtaidistance import dtw, dtw_ndim
from scipy.interpolate import RegularGridInterpolator
from sklearn.metrics import calinski_harabasz_score

from scoopcell.planners.contact_grid import ForceGrid
from scoopcell.planners.topology.scoop_plate import PlateLoadCase, PlateRegion

SERIES_FEATURES = ("centre_x_m", "centre_y_m")  # what DTW compares, as the thesis's Fig. 7.4


@dataclass(frozen=True)
class Blob:
    """One connected region of an up-sampled force map above the threshold (frame S, m, N)."""

    centre_x_m: float
    centre_y_m: float
    area_m2: float
    x0_m: float
    x1_m: float
    y0_m: float
    y1_m: float
    force_n: float  # the map's total force over the blob's cells

    def vector(self) -> np.ndarray:
        """(centre x, centre y, area, x0, x1, y0, y1, force)."""
        return np.array(
            [
                self.centre_x_m,
                self.centre_y_m,
                self.area_m2,
                self.x0_m,
                self.x1_m,
                self.y0_m,
                self.y1_m,
                self.force_n,
            ]
        )


def upsample(map_n: np.ndarray, grid: ForceGrid, factor: int = 8) -> tuple[np.ndarray, float]:
    """The map interpolated (linearly, between cell centres; nearest beyond them) onto a grid
    ``factor`` times finer over the whole plate; returns it and its pixel size (m)."""
    xs, ys = grid.centres_m()
    interp = RegularGridInterpolator((ys, xs), np.asarray(map_n, dtype=float), method="linear")
    px_m = grid.width_m / (grid.cols * factor)
    fx = np.clip((np.arange(grid.cols * factor) + 0.5) * px_m, xs[0], xs[-1])
    fy = np.clip((np.arange(grid.rows * factor) + 0.5) * grid.length_m / (grid.rows * factor), ys[0], ys[-1])
    yy, xx = np.meshgrid(fy, fx, indexing="ij")
    return interp(np.stack([yy, xx], axis=-1)), px_m


def blobs(map_n: np.ndarray, grid: ForceGrid, threshold_n: float, factor: int = 8) -> list[Blob]:
    """All 8-connected blobs of the up-sampled map above ``threshold_n``, largest first."""
    fine, px_m = upsample(map_n, grid, factor)
    py_m = grid.length_m / (grid.rows * factor)
    labels = skimage.measure.label(fine > threshold_n, connectivity=2)
    found = []
    for region in skimage.measure.regionprops(labels):
        r0, c0, r1, c1 = region.bbox
        cy, cx = region.centroid
        rows, cols = grid.cell_of((region.coords[:, 1] + 0.5) * px_m, (region.coords[:, 0] + 0.5) * py_m)
        cells = np.unique(rows * grid.cols + cols)
        found.append(
            Blob(
                centre_x_m=float((cx + 0.5) * px_m),
                centre_y_m=float((cy + 0.5) * py_m),
                area_m2=float(region.area * px_m * py_m),
                x0_m=float(c0 * px_m),
                x1_m=float(c1 * px_m),
                y0_m=float(r0 * py_m),
                y1_m=float(r1 * py_m),
                force_n=float(np.asarray(map_n).ravel()[cells].sum()),
            )
        )
    return sorted(found, key=lambda b: -b.area_m2)


def blob_series(maps_n: np.ndarray, grid: ForceGrid, threshold_n: float, factor: int = 8) -> np.ndarray:
    """(T', 8) the largest blob of each time step that has one (:meth:`Blob.vector`)."""
    rows = [b[0].vector() for m in maps_n if (b := blobs(m, grid, threshold_n, factor))]
    return np.array(rows).reshape(-1, 8)


def dtw_matrix(series: list[np.ndarray]) -> np.ndarray:
    """Symmetric DTW distances (dtaidistance, multi-dimensional, Euclidean steps) between the
    trials' blob-centre series (the first two columns of :func:`blob_series`)."""
    if any(len(s) == 0 for s in series):
        raise ValueError("every series needs at least one time step with a blob")
    seqs = [np.ascontiguousarray(s[:, : len(SERIES_FEATURES)], dtype=np.double) for s in series]
    D = np.asarray(
        dtw_ndim.distance_matrix(seqs, use_c=bool(dtw.try_import_c(verbose=False)), inner_dist="euclidean")
    )
    D = np.where(np.isfinite(D), D, 0.0)
    return np.asarray(np.maximum(D, D.T))


def _pam_swap(D: np.ndarray, medoids: list[int], max_swaps: int) -> tuple[list[int], float]:
    """PAM's SWAP: the best improving medoid/non-medoid exchange, until none improves."""
    k, n = len(medoids), len(D)
    cost = float(D[:, medoids].min(axis=1).sum())
    for _ in range(max_swaps):
        best = (cost, -1, -1)
        for slot in range(k):
            others = D[:, [m for i, m in enumerate(medoids) if i != slot]]
            rest = others.min(axis=1) if others.shape[1] else np.full(n, np.inf)
            costs = np.minimum(rest[:, None], D).sum(axis=0)  # each point as this slot's medoid
            costs[medoids] = np.inf
            candidate = int(np.argmin(costs))
            if costs[candidate] < best[0] - 1e-12:
                best = (float(costs[candidate]), slot, candidate)
        if best[1] < 0:
            break
        cost, medoids[best[1]] = best[0], best[2]
    return medoids, cost


def k_medoids(
    D: np.ndarray, k: int, seed: int = 0, restarts: int = 4, max_swaps: int = 200
) -> tuple[np.ndarray, np.ndarray, float]:
    """Partitioning Around Medoids on a distance matrix: BUILD (greedy) then SWAP, and SWAP again
    from ``restarts`` seeded random medoid sets (SWAP is a local search); the lowest total
    distance wins. Returns the medoids' indices, each point's label (index into the medoids)
    and the total distance of the points to their medoids."""
    n = len(D)
    if not 1 <= k <= n:
        raise ValueError(f"k must be in [1, {n}], got {k}")
    rng = np.random.default_rng(seed)
    medoids = [int(np.argmin(D.sum(axis=1)))]
    while len(medoids) < k:
        gains = np.maximum(D[:, medoids].min(axis=1)[None, :] - D, 0.0).sum(axis=1)
        gains[medoids] = -1.0
        medoids.append(int(np.argmax(gains)))
    starts = [medoids] + [[int(i) for i in rng.choice(n, k, replace=False)] for _ in range(restarts)]
    best_meds, best_cost = _pam_swap(D, starts[0], max_swaps)
    for start in starts[1:]:
        meds, cost = _pam_swap(D, start, max_swaps)
        if cost < best_cost - 1e-12:
            best_meds, best_cost = meds, cost
    meds_arr = np.array(best_meds)
    return meds_arr, np.argmin(D[:, meds_arr], axis=1), best_cost


def resampled(series: np.ndarray, samples: int = 20) -> np.ndarray:
    """A series' blob centres resampled to ``samples`` time steps, flattened (CH's features)."""
    s = series[:, : len(SERIES_FEATURES)]
    t = np.linspace(0.0, 1.0, len(s))
    ti = np.linspace(0.0, 1.0, samples)
    return np.concatenate([np.interp(ti, t, s[:, d]) for d in range(s.shape[1])])


@dataclass
class ClusterAnalysis:
    """K-medoids on DTW distances with k chosen by Calinski–Harabasz."""

    k: int
    labels: np.ndarray
    medoids: np.ndarray
    ch_scores: dict[int, float]


def cluster_trials(
    series: list[np.ndarray], ks: tuple[int, ...] = (2, 3, 4, 5), seed: int = 0
) -> ClusterAnalysis:
    """Cluster trials by their blob series; k is the one of ``ks`` with the highest CH index
    (scikit-learn, on the resampled series). Fewer than 3 trials: one cluster."""
    n = len(series)
    if n < 3:
        return ClusterAnalysis(1, np.zeros(n, int), np.array([0] * min(n, 1)), {})
    D = dtw_matrix(series)
    X = np.stack([resampled(s) for s in series])
    scores: dict[int, float] = {}
    fits: dict[int, tuple[np.ndarray, np.ndarray]] = {}
    for k in ks:
        if k >= n:
            continue
        meds, labels, _ = k_medoids(D, k, seed)
        if len(np.unique(labels)) < 2:
            continue
        scores[k] = float(calinski_harabasz_score(X, labels))
        fits[k] = (meds, labels)
    if not scores:
        return ClusterAnalysis(1, np.zeros(n, int), np.array([0]), {})
    k = max(scores, key=lambda key: scores[key])
    return ClusterAnalysis(k, fits[k][1], fits[k][0], scores)


@dataclass(frozen=True)
class ClusterRegion:
    """Where one cluster's blobs settle (the last third of each member's series): centre mean
    and standard deviation, the mean bounding box (frame S, m) and the mean blob force (N)."""

    members: int
    centre_x_m: float
    centre_x_std_m: float
    centre_y_m: float
    centre_y_std_m: float
    region: PlateRegion
    force_n: float


def cluster_regions(series: list[np.ndarray], analysis: ClusterAnalysis) -> list[ClusterRegion]:
    """The steady region of each cluster, largest cluster first."""
    out = []
    for label in range(analysis.k):
        members = [s for s, lab in zip(series, analysis.labels, strict=True) if lab == label]
        if not members:
            continue
        tails = np.concatenate([s[-max(1, len(s) // 3) :] for s in members])
        mean = tails.mean(axis=0)
        out.append(
            ClusterRegion(
                members=len(members),
                centre_x_m=float(mean[0]),
                centre_x_std_m=float(tails[:, 0].std()),
                centre_y_m=float(mean[1]),
                centre_y_std_m=float(tails[:, 1].std()),
                region=PlateRegion(float(mean[3]), float(mean[4]), float(mean[5]), float(mean[6])),
                force_n=float(mean[7]),
            )
        )
    return sorted(out, key=lambda c: -c.members)


def load_case(
    success: list[ClusterRegion], failure: list[ClusterRegion], min_force_n: float = 0.5
) -> PlateLoadCase:
    """The SIMP load case: each success cluster's region loaded with its blob force, each
    failure cluster's region fixed (thesis ch. 7.2.3)."""
    return PlateLoadCase(
        loads=tuple((c.region, max(c.force_n, min_force_n)) for c in success),
        fixed=tuple(c.region for c in failure),
    )
