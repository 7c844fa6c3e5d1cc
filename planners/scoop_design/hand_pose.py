"""The hand pose of a top grasp beside a wall, for a hand whose scoop is already chosen (thesis
ch. 6.3): with a scoop x̂, the best hand yaw γh by Eq. 6.1 (``top_grasp.TopScoopGraspModel``:
the hand placed against the wall by its scoop), searched on a grid of yaws; with no scoop, the
best x = [x, y, z, γ] by the GII (``bare_top_grasp.BareTopGraspModel``) by the GA of
``planners.genetic`` (the thesis: "an optimization problem similar to the one of Chapter 3")."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from scoopcell.planners.genetic import GASettings, maximise
from scoopcell.planners.grippers.scoop_part import ScoopParams
from scoopcell.planners.hand_closure import TopGraspHand
from scoopcell.planners.objects import GraspObject
from scoopcell.planners.scoop_design.bare_top_grasp import BareTopGraspModel, yaw_pose
from scoopcell.planners.scoop_design.top_grasp import TopScoopGraspModel

BARE_GA = GASettings(population=60, min_generations=15, max_generations=40)


@dataclass(frozen=True)
class TopGraspPlan:
    """A planned top grasp: T_object_hand (H, the palm's underside centre, in O; m), what the
    quasi-static model scores it, and how many digits (and whether the scoop) touch."""

    T_object_hand: np.ndarray
    fitness: float
    gii: float
    digit_contacts: int
    scoop_contact: bool


def plan_with_scoop(
    obj: GraspObject, hand: TopGraspHand, scoop: ScoopParams, wall_yaw_rad: float, yaw_samples: int = 72
) -> TopGraspPlan | None:
    """The best hand yaw for ``scoop`` beside the wall at ``wall_yaw_rad`` (O): the pose the
    model places the hand at before its digits close, its scoop's outer face on the model's
    wall (the hull's support along γc + the scoop's thickness). None when no yaw is feasible
    with the scoop touching the object and a grasp of positive GII."""
    model = TopScoopGraspModel(obj, hand, wall_yaw_rad=wall_yaw_rad)
    yaws = np.linspace(-math.pi, math.pi, yaw_samples, endpoint=False)
    X = np.column_stack([np.tile(scoop.vector(), (len(yaws), 1)), yaws])
    e = model.evaluate(X)
    ok = e["feasible"] & e["scoop_contact"] & (e["gii"] > 0.0)
    if not ok.any():
        return None
    best = int(np.argmax(np.where(ok, e["fitness"], -np.inf)))
    p_H = model.place(X[best : best + 1])["p_H"][0]
    return TopGraspPlan(
        yaw_pose(p_H, float(yaws[best])),
        float(e["fitness"][best]),
        float(e["gii"][best]),
        int(e["digit_contacts"][best]),
        True,
    )


def plan_bare(
    obj: GraspObject,
    hand: TopGraspHand,
    wall_yaw_rad: float,
    seed: int = 0,
    settings: GASettings | None = None,
    wall_distance_m: float | None = None,
) -> TopGraspPlan | None:
    """The best bare-hand pose beside the wall at ``wall_yaw_rad`` (O; ``wall_distance_m``
    from O's origin where it was seen, else touching the hull); None when no pose is feasible
    with a grasp of positive GII."""
    model = BareTopGraspModel(obj, hand, wall_yaw_rad=wall_yaw_rad, wall_distance_m=wall_distance_m)
    lo, hi = model.bounds()
    result = maximise(lambda X: model.evaluate(X)["fitness"], lo, hi, seed=seed, settings=settings or BARE_GA)
    e = model.evaluate(result.x[None])
    if not bool(e["feasible"][0]) or float(e["gii"][0]) <= 0.0:
        return None
    return TopGraspPlan(
        model.palm_pose(result.x),
        float(e["fitness"][0]),
        float(e["gii"][0]),
        int(e["digit_contacts"][0]),
        False,
    )
