"""Stochastic rank-based prioritised experience replay (Schaul et al. 2016, the variant VPG
and thesis ch. 5.2.3 use): transitions sorted by their priority (the last |TD error|), the
transition of rank k (1 = the largest) drawn with probability ∝ k^−α — a power law over ranks,
so the draw does not depend on the errors' scale, only on their order."""

from __future__ import annotations

import numpy as np


class RankPrioritizedReplay:
    """Priorities of stored transitions (indices 0…n−1 into the caller's store) and draws by rank."""

    def __init__(self, alpha: float = 0.7) -> None:
        if alpha < 0:
            raise ValueError("alpha must be ≥ 0")
        self.alpha = alpha
        self._priority: list[float] = []

    def __len__(self) -> int:
        return len(self._priority)

    def add(self, priority: float | None = None) -> int:
        """Register a new transition (with the largest priority so far unless given); its index."""
        p = max(self._priority, default=1.0) if priority is None else float(priority)
        self._priority.append(abs(p))
        return len(self._priority) - 1

    def update(self, index: int, priority: float) -> None:
        """Set a transition's priority (its new |TD error|)."""
        self._priority[index] = abs(float(priority))

    def rank_probabilities(self) -> np.ndarray:
        """P(draw) of each stored transition (same order as the indices)."""
        n = len(self._priority)
        if n == 0:
            return np.zeros(0)
        # by priority, the newest first among equals (a new transition outranks its ties)
        order = np.lexsort((-np.arange(n), -np.asarray(self._priority)))
        ranks = np.empty(n)
        ranks[order] = np.arange(1, n + 1)
        w = ranks ** (-self.alpha)
        return np.asarray(w / w.sum(), dtype=float)

    def sample(self, rng: np.random.Generator, k: int = 1) -> np.ndarray:
        """``k`` indices drawn by rank (with replacement)."""
        if not self._priority:
            raise ValueError("the replay is empty")
        return rng.choice(len(self._priority), size=k, p=self.rank_probabilities())

    def state(self) -> list[float]:
        """The priorities, to save with a checkpoint."""
        return list(self._priority)

    def load(self, priorities: list[float]) -> None:
        """Restore saved priorities."""
        self._priority = [abs(float(p)) for p in priorities]
