"""Pre-grasp primitives (thesis ch. 4.2.2): per object class, K-means on the demonstrations'
orientations and heights (o, h_z), the number of clusters chosen by the silhouette score, gives
the candidate primitives; each is a Gaussian mixture over [p, d] (the pre-grasp vector of
``planners.primitives.pregrasp`` and the object properties), K by BIC, and Gaussian Mixture
Regression gives the pre-grasp p for a new object's d (Eq. 4.2–4.3).

The class of a new object: the bounding-box model's classes are the components of a mixture
over the training boxes d = [l, w, h] (K by BIC, 5 in the thesis), a new box's class the
component of highest responsibility; the shape model's classes are the four shapes (the voxel
CNN says which)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Literal

import numpy as np

from scoopcell.planners.mixtures import MixtureFit, fit_mixture_bic, kmeans_by_silhouette, regress
from scoopcell.planners.primitives.pregrasp import (
    HEIGHT_COLUMN,
    ORIENTATION_COLUMNS,
    POSE_DIM,
    Strategy,
    strategy_of,
)

Approach = Literal["bbox", "shape"]


@dataclass(frozen=True)
class Primitive:
    """One candidate primitive of a class: its mixture over [p (8), d], the strategy its mean
    pre-grasp belongs to, and how many demonstrations it was fitted on."""

    object_class: str
    index: int
    strategy: Strategy
    mixture: MixtureFit
    n_demos: int
    d_range: tuple[np.ndarray, np.ndarray] | None = None  # the demonstrations' d, least and most

    @property
    def d_dim(self) -> int:
        """The length of the object properties d."""
        return int(self.mixture.means.shape[1]) - POSE_DIM

    def pregrasp(self, d: np.ndarray) -> np.ndarray:
        """GMR: the pre-grasp p (8,) for object properties ``d`` (m), each taken within the
        range the primitive's demonstrations spanned (a mixture's regression extrapolates
        linearly and far: a box twice as tall as any demonstrated would put the hand under the
        table)."""
        d = np.asarray(d, dtype=float).reshape(1, -1)
        if d.shape[1] != self.d_dim:
            raise ValueError(f"primitive {self.name} takes d of length {self.d_dim}, got {d.shape[1]}")
        if self.d_range is not None:
            d = np.clip(d, self.d_range[0], self.d_range[1])
        cols = np.arange(POSE_DIM, POSE_DIM + self.d_dim)
        return np.asarray(regress(self.mixture, cols, d)[0])

    @property
    def name(self) -> str:
        """``<class>/<index>`` (e.g. ``cuboid/2``)."""
        return f"{self.object_class}/{self.index}"

    def to_json(self) -> dict[str, object]:
        """Plain data for a model file."""
        return {
            "object_class": self.object_class,
            "index": self.index,
            "strategy": self.strategy,
            "n_demos": self.n_demos,
            "mixture": self.mixture.to_json(),
            "d_range": None if self.d_range is None else [r.tolist() for r in self.d_range],
        }

    @classmethod
    def from_json(cls, data: dict[str, object]) -> Primitive:
        """The inverse of ``to_json``."""
        mix = data["mixture"]
        assert isinstance(mix, dict)
        strategy = str(data["strategy"])
        assert strategy in ("A", "B", "C")
        return cls(
            str(data["object_class"]),
            int(data["index"]),  # type: ignore[call-overload]
            strategy,  # type: ignore[arg-type]
            MixtureFit.from_json(mix),
            int(data["n_demos"]),  # type: ignore[call-overload]
            _range(data.get("d_range")),
        )


def _range(data: object) -> tuple[np.ndarray, np.ndarray] | None:
    if not isinstance(data, list) or len(data) != 2:
        return None
    return np.asarray(data[0], dtype=float), np.asarray(data[1], dtype=float)


PRIMITIVE_REG_COVAR = 0.05  # of each standardised variable's variance: a few demonstrations per component
# a demonstration approaching more than this from its cluster's mean direction (circular) is
# left out of that primitive: fewer than ``min_demos`` such, it cannot be a primitive of its
# own, and averaged in (as an angle, φ ≈ +90° with one at −90°) it turns the primitive's hand
# away from every demonstration
OPPOSITE_APPROACH_RAD = math.pi / 2


def _same_approach(phi_rad: np.ndarray) -> np.ndarray:
    """Which of a cluster's approach directions φ (rad) lie within ``OPPOSITE_APPROACH_RAD`` of
    their circular mean (all of them where the directions have no mean: spread evenly)."""
    c, s = float(np.cos(phi_rad).mean()), float(np.sin(phi_rad).mean())
    if math.hypot(c, s) < 1e-6:
        return np.ones(len(phi_rad), dtype=bool)
    off = np.angle(np.exp(1j * (np.asarray(phi_rad) - math.atan2(s, c))))
    return np.asarray(np.abs(off) <= OPPOSITE_APPROACH_RAD)


def fit_class_primitives(
    object_class: str,
    poses: np.ndarray,
    properties: np.ndarray,
    seed: int = 0,
    n_candidates: tuple[int, ...] = (2, 3, 4, 5, 6),
    k_candidates: tuple[int, ...] = (1, 2, 3, 4, 5),
    min_demos: int = 4,
) -> list[Primitive]:
    """The primitives of one class from its demonstrations' pre-grasps ``poses`` (N, 8) and
    object properties ``properties`` (N, k): clusters of (o, h_z) by K-means and the silhouette
    among the clusterings whose every cluster holds ``min_demos`` demonstrations (one cluster
    where none does), one mixture over [p, d] per cluster, ordered by strategy, then by the
    approach direction φ. A cluster's demonstrations that approach from the opposite side of
    the rest are left out of its primitive (``OPPOSITE_APPROACH_RAD``)."""
    P = np.asarray(poses, dtype=float)
    D = np.asarray(properties, dtype=float).reshape(len(P), -1)
    if len(P) < min_demos:
        return []
    features = P[:, [*ORIENTATION_COLUMNS, HEIGHT_COLUMN]]
    clusters = kmeans_by_silhouette(features, n_candidates, seed, min_cluster_size=min_demos)
    found: list[tuple[Strategy, float, MixtureFit, int, tuple[np.ndarray, np.ndarray]]] = []
    for c in range(clusters.n):
        members = clusters.labels == c
        members[members] = _same_approach(P[members, 3])
        if members.sum() < min_demos:
            continue
        X = np.hstack([P[members], D[members]])
        mix = fit_mixture_bic(
            X, k_candidates, seed, min_samples_per_component=min_demos, reg_covar=PRIMITIVE_REG_COVAR
        )
        mean_p = (mix.weights[:, None] * mix.means).sum(0)[:POSE_DIM]
        d_range = (D[members].min(0), D[members].max(0))
        found.append((strategy_of(mean_p), float(mean_p[3]), mix, int(members.sum()), d_range))
    found.sort(key=lambda f: (f[0], f[1]))
    return [Primitive(object_class, i, s, mix, n, r) for i, (s, _, mix, n, r) in enumerate(found)]


@dataclass(frozen=True)
class BoxClasses:
    """The bounding-box model's classes: a mixture over training boxes [l, w, h] (m)."""

    mixture: MixtureFit

    def classify(self, lwh_m: np.ndarray) -> str:
        """The class (``"1"`` … ``"K"``, numbered by the components' mean volume) of a box."""
        return self.ranked(lwh_m)[0]

    def ranked(self, lwh_m: np.ndarray) -> list[str]:
        """Every class, the most responsible for the box first."""
        reg = self.mixture.regressor
        resp = reg.to_responsibilities(np.asarray(lwh_m, dtype=float).reshape(1, 3))[0]
        names = self.names()
        return [names[i] for i in np.argsort(-resp, kind="stable")]

    def names(self) -> list[str]:
        """Each component's class name, in component order."""
        volume = np.prod(self.mixture.means, axis=1)
        rank = np.empty(len(volume), dtype=int)
        rank[np.argsort(volume)] = np.arange(len(volume))
        return [str(r + 1) for r in rank]

    def labels(self) -> list[str]:
        """The training boxes' classes."""
        names = self.names()
        return [names[i] for i in self.mixture.labels]


def fit_box_classes(
    lwh_m: np.ndarray, seed: int = 0, k_candidates: tuple[int, ...] = (1, 2, 3, 4, 5, 6, 7, 8)
) -> BoxClasses:
    """The classes of the bounding-box model (K by BIC over the boxes of every demonstration)."""
    return BoxClasses(fit_mixture_bic(np.asarray(lwh_m, dtype=float), k_candidates, seed))
