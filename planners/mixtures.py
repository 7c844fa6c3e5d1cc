"""Gaussian mixtures as the thesis's learning chapters use them (ch. 4 and 6): a full-covariance
``GaussianMixture`` (scikit-learn, EM initialised by K-means) with K chosen by the Bayesian
Information Criterion, K-means with the number of clusters chosen by the silhouette score, and
Gaussian Mixture Regression over a fitted mixture (the ``gmr`` package).

Variables of mixed units (metres, radians) are standardised before fitting, because K-means —
which starts EM and is the silhouette's clustering — measures Euclidean distances; the fitted
mixture is given back in the data's own units (an affine map of a mixture is a mixture), so
regression reads and answers in those units."""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from gmr import GMM
from sklearn.cluster import KMeans
from sklearn.metrics import silhouette_score
from sklearn.mixture import GaussianMixture
from threadpoolctl import threadpool_limits

DEFAULT_K = (1, 2, 3, 4, 5, 6, 7, 8)


@dataclass(frozen=True)
class MixtureFit:
    """The mixture BIC chose, in the data's units: K, the BIC of every K tried, the components'
    weights (K,), means (K, d) and covariances (K, d, d), and each sample's component."""

    k: int
    bic: dict[int, float]
    weights: np.ndarray
    means: np.ndarray
    covariances: np.ndarray
    labels: np.ndarray

    @functools.cached_property
    def regressor(self) -> GMM:
        """The mixture as a ``gmr.GMM`` (for Gaussian Mixture Regression), made once."""
        return GMM(self.k, priors=self.weights, means=self.means, covariances=self.covariances)

    def to_json(self) -> dict[str, object]:
        """The mixture as plain lists (the labels are the training data's, left out)."""
        return {
            "k": self.k,
            "bic": {str(k): v for k, v in self.bic.items()},
            "weights": self.weights.tolist(),
            "means": self.means.tolist(),
            "covariances": self.covariances.tolist(),
        }

    @classmethod
    def from_json(cls, data: dict[str, object]) -> MixtureFit:
        """The inverse of ``to_json``."""
        bic = data["bic"]
        assert isinstance(bic, dict)
        return cls(
            k=int(data["k"]),  # type: ignore[call-overload]
            bic={int(k): float(v) for k, v in bic.items()},
            weights=np.asarray(data["weights"], dtype=float),
            means=np.asarray(data["means"], dtype=float),
            covariances=np.asarray(data["covariances"], dtype=float),
            labels=np.zeros(0, dtype=int),
        )


def _scale(X: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    mu, sd = X.mean(0), X.std(0)
    return mu, np.where(sd > 1e-12, sd, 1.0)


def fit_mixture_bic(
    samples: np.ndarray,
    k_candidates: tuple[int, ...] = DEFAULT_K,
    seed: int = 0,
    min_samples_per_component: int = 1,
    reg_covar: float = 1e-4,
) -> MixtureFit:
    """Fit a full-covariance mixture for every K in ``k_candidates`` that leaves at least
    ``min_samples_per_component`` samples per component (and fewer components than samples),
    on standardised variables, and keep the one of least BIC. ``reg_covar`` is added to the
    standardised covariances' diagonals (a floor of 1 % of each variable's spread)."""
    X = np.asarray(samples, dtype=float)
    if X.ndim != 2 or len(X) < 2:
        raise ValueError(f"a mixture needs a (n ≥ 2, d) sample array, got shape {X.shape}")
    mu, sd = _scale(X)
    Z = (X - mu) / sd
    fits: dict[int, GaussianMixture] = {}
    with threadpool_limits(1):  # small fits: threads only contend (11 s against 1.8 s on 2 busy cores)
        for k in k_candidates:
            if k >= len(Z) or k * min_samples_per_component > len(Z):
                continue
            gm = GaussianMixture(
                k,
                covariance_type="full",
                init_params="kmeans",
                n_init=3,
                random_state=seed,
                reg_covar=reg_covar,
            )
            fits[k] = gm.fit(Z)
    if not fits:
        raise ValueError(f"too few samples ({len(Z)}) for any of K = {k_candidates}")
    bic = {k: float(gm.bic(Z)) for k, gm in fits.items()}
    k_best = min(bic, key=lambda k: bic[k])
    gm = fits[k_best]
    covs = gm.covariances_ * np.outer(sd, sd)[None]
    return MixtureFit(k_best, bic, gm.weights_.copy(), gm.means_ * sd + mu, covs, gm.predict(Z))


@dataclass(frozen=True)
class KMeansBySilhouette:
    """The clustering the silhouette score chose: n, the score of every n tried, the labels and
    the centres (data units)."""

    n: int
    scores: dict[int, float]
    labels: np.ndarray
    centres: np.ndarray


def kmeans_by_silhouette(
    samples: np.ndarray,
    n_candidates: tuple[int, ...] = (2, 3, 4, 5, 6),
    seed: int = 0,
    min_cluster_size: int = 1,
) -> KMeansBySilhouette:
    """K-means (standardised variables) for every n in ``n_candidates`` below the sample count
    whose clusters all hold ``min_cluster_size`` samples, keeping the n of highest silhouette
    score; one cluster where no n qualifies (or with fewer than three samples)."""
    X = np.asarray(samples, dtype=float)
    mu, sd = _scale(X)
    Z = (X - mu) / sd
    scores: dict[int, float] = {}
    fits: dict[int, KMeans] = {}
    with threadpool_limits(1):
        for n in n_candidates:
            if n < 2 or n >= len(Z):
                continue
            km = KMeans(n, n_init=10, random_state=seed).fit(Z)
            sizes = np.bincount(km.labels_, minlength=n)
            if len(set(km.labels_.tolist())) < 2 or sizes.min() < min_cluster_size:
                continue
            fits[n] = km
            scores[n] = float(silhouette_score(Z, km.labels_))
    if not fits:
        return KMeansBySilhouette(1, {}, np.zeros(len(X), dtype=int), X.mean(0, keepdims=True))
    n_best = max(scores, key=lambda n: scores[n])
    km = fits[n_best]
    return KMeansBySilhouette(n_best, scores, km.labels_.copy(), km.cluster_centers_ * sd + mu)


def regress(fit: MixtureFit, input_columns: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Gaussian Mixture Regression (thesis Eq. 4.2–4.3): the conditional mean of the other
    columns given ``x`` at ``input_columns``; ``x`` (m, len(input_columns)) or one row."""
    X = np.atleast_2d(np.asarray(x, dtype=float))
    return np.asarray(fit.regressor.predict(np.asarray(input_columns), X))
