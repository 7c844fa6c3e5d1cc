"""The clustering of thesis ch. 6.2.3: the optimal scoops x̂ of every object–wall pair modelled
by a Gaussian mixture (scikit-learn's ``GaussianMixture``, EM initialised by K-means), K chosen
by the Bayesian Information Criterion; each component's mean is one scoop to build (Table 6.1).
The variables are standardised first (metres and radians differ in scale; K-means, which
starts EM, measures distances), and the means are given back in their units."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from sklearn.mixture import GaussianMixture
from threadpoolctl import threadpool_limits


@dataclass(frozen=True)
class ScoopClusters:
    """The mixture BIC chose: K, the BIC of every K tried, each component's mean (K, d) and
    weight, and each sample's component."""

    k: int
    bic: dict[int, float]
    means: np.ndarray
    weights: np.ndarray
    labels: np.ndarray


def cluster_scoops(
    samples: np.ndarray, k_candidates: tuple[int, ...] = (1, 2, 3, 4, 5, 6, 7, 8), seed: int = 0
) -> ScoopClusters:
    """Fit a full-covariance mixture for every K (fewer than the samples) and keep the one of
    least BIC; components ordered by their first variable (δx), then the second."""
    X = np.asarray(samples, dtype=float)
    mu, sd = X.mean(0), X.std(0)
    sd = np.where(sd > 0, sd, 1.0)
    Z = (X - mu) / sd
    fits: dict[int, GaussianMixture] = {}
    with threadpool_limits(1):  # small fits: threads only contend (11 s against 1.8 s on 2 busy cores)
        for k in k_candidates:
            if k >= len(Z):
                continue
            gm = GaussianMixture(
                k, covariance_type="full", init_params="kmeans", n_init=3, random_state=seed, reg_covar=1e-4
            )
            fits[k] = gm.fit(Z)
    if not fits:
        raise ValueError(f"too few samples ({len(Z)}) for any of K = {k_candidates}")
    bic = {k: float(gm.bic(Z)) for k, gm in fits.items()}
    k_best = min(bic, key=lambda k: bic[k])
    gm = fits[k_best]
    means = gm.means_ * sd + mu
    order = np.lexsort((means[:, 1], means[:, 0]))
    remap = np.empty(k_best, dtype=int)
    remap[order] = np.arange(k_best)
    return ScoopClusters(k_best, bic, means[order], gm.weights_[order], remap[gm.predict(Z)])
