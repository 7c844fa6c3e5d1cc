"""Trajectory models (thesis ch. 4.2.4): the demonstrations of one strategy, each expressed in
its own pre-grasp frame (so every one ends at the identity), aligned to a common time base by
Dynamic Time Warping (``dtaidistance``), modelled by a Gaussian mixture over (t, c) (K by BIC,
Eq. 4.4), and reproduced by Gaussian Mixture Regression over t.

A Cartesian pose c is its position (m) and rotation vector (rad) in the pre-grasp frame; t
runs from 0 (the demonstration's start) to 1 (the fingers close)."""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np
from dtaidistance import dtw_ndim
from scipy.spatial.transform import Rotation

from scoopcell.planners.mixtures import MixtureFit, fit_mixture_bic, regress


def pose_to_c(T_pregrasp_hand: np.ndarray) -> np.ndarray:
    """c (6,): position and rotation vector of a pose in the pre-grasp frame."""
    T = np.asarray(T_pregrasp_hand)
    return np.concatenate([T[:3, 3], Rotation.from_matrix(T[:3, :3]).as_rotvec()])


def c_to_pose(c: np.ndarray) -> np.ndarray:
    """The inverse of ``pose_to_c``: T_pregrasp_hand (4×4)."""
    T = np.eye(4)
    T[:3, :3] = Rotation.from_rotvec(np.asarray(c)[3:6]).as_matrix()
    T[:3, 3] = np.asarray(c)[:3]
    return T


def relative_path(T_world_hand: np.ndarray, T_world_pregrasp: np.ndarray) -> np.ndarray:
    """A demonstration's hand poses (n, 4, 4) as c (n, 6) in its pre-grasp frame."""
    inv = np.linalg.inv(T_world_pregrasp)
    return np.stack([pose_to_c(inv @ T) for T in np.asarray(T_world_hand)])


def align_to(reference: np.ndarray, path: np.ndarray) -> np.ndarray:
    """``path`` (m, d) warped onto the time base of ``reference`` (n, d) by DTW: for each of
    the reference's samples, the mean of the path's samples the warping path matches to it."""
    ref, p = np.asarray(reference, dtype=np.double), np.asarray(path, dtype=np.double)
    warp = dtw_ndim.warping_path(ref, p)
    out = np.zeros_like(ref)
    count = np.zeros(len(ref))
    for i, j in warp:
        out[i] += p[j]
        count[i] += 1
    return out / count[:, None]


def align_all(paths: list[np.ndarray]) -> np.ndarray:
    """Every path on the time base of the one of median length: (N, n, d)."""
    if not paths:
        raise ValueError("no trajectories to align")
    reference = sorted(paths, key=len)[len(paths) // 2]
    return np.stack([align_to(reference, p) for p in paths])


@dataclass(frozen=True)
class TrajectoryModel:
    """The mixture over (t, c) of one strategy's aligned demonstrations (t in [0, 1])."""

    strategy: str
    mixture: MixtureFit
    n_demos: int

    @functools.cached_property
    def _paths(self) -> dict[int, np.ndarray]:
        """The regressed paths by sample count."""
        return {}

    def path(self, n: int = 20) -> np.ndarray:
        """c(t) at ``n`` times from 0 to 1 (n, 6), in the pre-grasp frame; the last pose is the
        pre-grasp itself (the mixture's small residual there is removed by a linear blend).
        The model's only input is t, so the path of each n is regressed once and kept."""
        cache = self._paths
        if n not in cache:
            t = np.linspace(0.0, 1.0, n)
            c = regress(self.mixture, np.array([0]), t[:, None])
            cache[n] = np.asarray(c - t[:, None] * c[-1][None])
        return cache[n].copy()

    def world_path(self, T_world_pregrasp: np.ndarray, n: int = 20) -> np.ndarray:
        """The reproduced hand poses in the world (n, 4, 4), ending at ``T_world_pregrasp``."""
        return np.stack([np.asarray(T_world_pregrasp) @ c_to_pose(c) for c in self.path(n)])

    def to_json(self) -> dict[str, object]:
        """Plain data for a model file."""
        return {"strategy": self.strategy, "n_demos": self.n_demos, "mixture": self.mixture.to_json()}

    @classmethod
    def from_json(cls, data: dict[str, object]) -> TrajectoryModel:
        """The inverse of ``to_json``."""
        mix = data["mixture"]
        assert isinstance(mix, dict)
        return cls(str(data["strategy"]), MixtureFit.from_json(mix), int(data["n_demos"]))  # type: ignore[call-overload]


def fit_trajectory_model(
    strategy: str,
    paths: list[np.ndarray],
    seed: int = 0,
    k_candidates: tuple[int, ...] = (3, 4, 5, 6, 7, 8, 10),
) -> TrajectoryModel:
    """Align ``paths`` (each (m_i, 6) in its pre-grasp frame) by DTW and fit the (t, c) mixture."""
    aligned = align_all(paths)
    n = aligned.shape[1]
    t = np.tile(np.linspace(0.0, 1.0, n), len(aligned))[:, None]
    X = np.hstack([t, aligned.reshape(-1, aligned.shape[2])])
    return TrajectoryModel(strategy, fit_mixture_bic(X, k_candidates, seed), len(paths))
