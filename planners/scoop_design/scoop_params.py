"""The design variables of thesis ch. 6.2.2: a scoop's x̂ = [δx, δy, l, w, γs]
(``planners.grippers.scoop_part.ScoopParams``) with the hand's yaw γh appended,
x = [x̂, γh], and the box the optimisation searches."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from scoopcell.planners.grippers.scoop_part import SCOOP_VARIABLES

DESIGN_VARIABLES = (*SCOOP_VARIABLES, "hand_yaw_rad")


@dataclass(frozen=True)
class DesignBounds:
    """The box the GA searches for x = [δx, δy, l, w, γs, γh] (m, rad)."""

    dx_m: tuple[float, float] = (0.0, 0.10)
    dy_m: tuple[float, float] = (-0.04, 0.04)
    length_m: tuple[float, float] = (0.04, 0.12)
    width_m: tuple[float, float] = (0.04, 0.10)
    yaw_rad: tuple[float, float] = (-math.pi / 6, math.pi / 6)
    hand_yaw_rad: tuple[float, float] = (-math.pi, math.pi)

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) in the order of ``DESIGN_VARIABLES``."""
        pairs = [getattr(self, k) for k in DESIGN_VARIABLES]
        return np.array([p[0] for p in pairs]), np.array([p[1] for p in pairs])
