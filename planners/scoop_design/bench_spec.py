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
    mounted scoop's plate has friction ``scoop_friction`` (printed ABS)."""

    gripper: SoftHandSpec = SoftHandSpec()
    scoop_friction: Annotated[float, Field(ge=0.0, le=2.0)] = 0.5
