"""A genetic algorithm for bounded continuous maximisation, as the thesis's grasp planner used
MATLAB's ``ga`` (ch. 3.2.2): a population of 50, tournament selection, scattered crossover
(each variable from one parent or the other by a random binary mask), adaptive mutation
(random directions whose step grows after a generation that improved the best fitness and
shrinks after one that did not), elitism, and a stop when the average relative change of the
best fitness over the last generations falls below δ = 0.05 — after at least ten
generations, from a first generation that is the fittest 50 of 300 random draws (with the δ
rule alone the search stopped after ~6 generations and its best varied by seed: an apple's
from 1.01 to 1.28 over ten seeds; now 1.23–1.29, ``benchmarks/scoop_grasp_plan.py``).

The fitness is evaluated for the whole population at once (``fitness(X) -> f``, X of shape
(population, dim)), so a vectorised fitness costs one call per generation. Seeded: the same
seed gives the same result.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

Fitness = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class GASettings:
    """The GA's parameters (defaults: the thesis's, MATLAB's where it did not say)."""

    population: int = 50
    tournament_size: int = 4
    crossover_fraction: float = 0.8  # of the non-elite children; the rest are mutants
    elite: int = 2
    delta: float = 0.05  # stop: average relative change of the best fitness below this …
    window: int = 5  # … over this many generations
    min_generations: int = 10  # the δ rule alone stopped after ~6, the best fitness then varied by seed
    max_generations: int = 60
    step0: float = 0.1  # initial mutation step, as a fraction of each variable's range
    initial_samples: int = 300  # the first generation: the fittest ``population`` of this many


@dataclass
class GAResult:
    """The best individual and how the search went."""

    x: np.ndarray
    fitness: float
    generations: int
    evaluations: int
    best_history: list[float] = field(default_factory=list)


def _tournament(rng: np.random.Generator, f: np.ndarray, n: int, size: int) -> np.ndarray:
    entrants = rng.integers(0, len(f), size=(n, size))
    return np.asarray(entrants[np.arange(n), np.argmax(f[entrants], axis=1)])


def maximise(
    fitness: Fitness,
    lower: np.ndarray,
    upper: np.ndarray,
    seed: int = 0,
    settings: GASettings | None = None,
) -> GAResult:
    """Maximise ``fitness`` over the box [lower, upper]; see the module doc."""
    s = settings or GASettings()
    rng = np.random.default_rng(seed)
    lo, hi = np.asarray(lower, dtype=float), np.asarray(upper, dtype=float)
    span = hi - lo
    dim = len(lo)
    X = lo + rng.random((max(s.initial_samples, s.population), dim)) * span
    f = np.asarray(fitness(X), dtype=float)
    evaluations = len(X)
    keep = np.argsort(-f)[: s.population]
    X, f = X[keep], f[keep]
    step = s.step0
    history = [float(f.max())]
    generation = 0
    for generation in range(1, s.max_generations + 1):
        order = np.argsort(-f)
        elite = X[order[: s.elite]]
        n_children = s.population - s.elite
        n_cross = round(s.crossover_fraction * n_children)
        a = X[_tournament(rng, f, n_cross, s.tournament_size)]
        b = X[_tournament(rng, f, n_cross, s.tournament_size)]
        mask = rng.random((n_cross, dim)) < 0.5
        crossed = np.where(mask, a, b)
        parents = X[_tournament(rng, f, n_children - n_cross, s.tournament_size)]
        directions = rng.normal(size=parents.shape)
        directions /= np.linalg.norm(directions, axis=1, keepdims=True) + 1e-12
        mutants = np.clip(parents + step * span * directions, lo, hi)
        X = np.vstack([elite, crossed, mutants])
        f_new = np.asarray(fitness(X), dtype=float)
        evaluations += len(X)
        improved = f_new.max() > history[-1] + 1e-12
        step = float(np.clip(step * (2.0 if improved else 0.5), 1e-3, 0.5))
        f = f_new
        history.append(float(f.max()))
        if generation >= s.min_generations and len(history) > s.window:
            recent = np.asarray(history[-s.window - 1 :])
            change = np.abs(np.diff(recent)) / np.maximum(np.abs(recent[1:]), 1e-12)
            if float(change.mean()) < s.delta:
                break
    best = int(np.argmax(f))
    return GAResult(X[best].copy(), float(f[best]), generation, evaluations, history)
