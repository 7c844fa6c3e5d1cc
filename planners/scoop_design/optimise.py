"""The optimisation of thesis ch. 6.2.2: for one object and one wall yaw, the GA of
``planners.genetic`` (the scoop-grasp planner's, not a second copy) maximises Eq. 6.1 over
x = [δx, δy, l, w, γs, γh] (``top_grasp.TopScoopGraspModel``)."""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

from scoopcell.planners.genetic import GASettings, maximise
from scoopcell.planners.hand_closure import TopGraspHand
from scoopcell.planners.objects import GraspObject
from scoopcell.planners.scoop_design.scoop_params import DESIGN_VARIABLES, DesignBounds
from scoopcell.planners.scoop_design.top_grasp import TopScoopGraspModel

# "an initial population of 100 individuals", tournament selection; at least 25 generations: with
# 10 most pairs stopped there, short of their optimum in l, w and δy, and the optima scattered
THESIS_GA = GASettings(population=100, min_generations=25)


@dataclass(frozen=True)
class PairOptimum:
    """The optimal x for one object–wall pair, what it scores and what it cost."""

    object: str
    wall_yaw_rad: float
    x: dict[str, float]  # by DESIGN_VARIABLES (m, rad)
    fitness: float
    gii: float
    alignment: float
    scoop_contact: bool
    digit_contacts: int
    generations: int
    evaluations: int
    time_s: float


def optimise_pair(
    obj: GraspObject,
    hand: TopGraspHand,
    wall_yaw_rad: float,
    seed: int = 0,
    bounds: DesignBounds | None = None,
    settings: GASettings | None = None,
) -> PairOptimum:
    """Run the GA for one object beside a wall at ``wall_yaw_rad`` (rad, object frame)."""
    t0 = time.perf_counter()
    model = TopScoopGraspModel(obj, hand, wall_yaw_rad=wall_yaw_rad)
    lo, hi = (bounds or DesignBounds()).arrays()
    result = maximise(model.fitness(), lo, hi, seed=seed, settings=settings or THESIS_GA)
    e = model.evaluate(result.x[None])
    x = dict(zip(DESIGN_VARIABLES, (round(float(v), 6) for v in result.x), strict=True))
    # γh wrapped to (−π, π]: the same hand pose whichever way the GA reached it
    x["hand_yaw_rad"] = round(math.remainder(x["hand_yaw_rad"], 2 * math.pi), 6)
    return PairOptimum(
        object=obj.name,
        wall_yaw_rad=round(wall_yaw_rad, 6),
        x=x,
        fitness=round(result.fitness, 6),
        gii=round(float(e["gii"][0]), 6),
        alignment=round(float(e["alignment"][0]), 6),
        scoop_contact=bool(e["scoop_contact"][0]),
        digit_contacts=int(e["digit_contacts"][0]),
        generations=result.generations,
        evaluations=model.evaluations,
        time_s=round(time.perf_counter() - t0, 4),
    )
