"""The clustering of thesis ch. 6.2.3: the optimal scoops x̂ of every object–wall pair modelled
by a Gaussian mixture (scikit-learn's ``GaussianMixture``, EM initialised by K-means), K chosen
by the Bayesian Information Criterion; each component's mean is one scoop to build (Table 6.1).
The variables are standardised first (metres and radians differ in scale; K-means, which
starts EM, measures distances), and the means are given back in their units."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from scoopcell.planners.mixtures import DEFAULT_K, fit_mixture_bic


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
    samples: np.ndarray, k_candidates: tuple[int, ...] = DEFAULT_K, seed: int = 0
) -> ScoopClusters:
    """The mixture of least BIC (``planners.mixtures.fit_mixture_bic``); components ordered by
    their first variable (δx), then the second."""
    fit = fit_mixture_bic(samples, k_candidates, seed)
    order = np.lexsort((fit.means[:, 1], fit.means[:, 0]))
    remap = np.empty(fit.k, dtype=int)
    remap[order] = np.arange(fit.k)
    return ScoopClusters(fit.k, fit.bic, fit.means[order], fit.weights[order], remap[fit.labels])
