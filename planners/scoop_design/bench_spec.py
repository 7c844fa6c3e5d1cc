"""The SoftHand bench of thesis ch. 6.3.3 as validated data: an arm with the simplified Pisa/IIT
SoftHand on its flange (a designed scoop is mounted per trial), on a grasp bench
(``planners.bench_spec``: table, wall, drop-off box, RGB-D camera)."""

from __future__ import annotations

from typing import Annotated

from pydantic import Field

from scoopcell.planners.bench_spec import ArmBenchSpec
from scoopcell.planners.grippers.soft_hand import SoftHandSpec


class SoftHandCellSpec(ArmBenchSpec):
    """The SoftHand bench: the arm with the SoftHand (``ArmBenchSpec`` for the rest); a
    mounted scoop's plate has friction ``scoop_friction`` (printed ABS, smooth: Bullet multiplies
    the two bodies' coefficients, so μ ≈ 0.25 on an object of the objects files' 0.5 and 0.5 on
    the wall; 0.9 gave the same 4 of 30 scoop grasps in Experiment 3 at 3 placements per object)."""

    gripper: SoftHandSpec = SoftHandSpec()
    scoop_friction: Annotated[float, Field(ge=0.0, le=2.0)] = 0.5
