"""A simple parallel-jaw gripper (the baseline of thesis ch. 5, like the RG2 of Zeng et al.'s
VPG): a palm block and two flat fingers on prismatic joints that close symmetrically (m, kg, N).

The tool frame (TCP) is midway between the fingertips; its z is the approach direction (the
flange's z), its y the direction the jaws close along."""

from __future__ import annotations

from typing import Literal

import coal
import numpy as np

from scoopcell.planners.collision import ToolPart
from scoopcell.planners.specs import NonNegFloat, PositiveFloat, StrictModel


class ParallelJawSpec(StrictModel):
    """The two-finger gripper's dimensions and motor: the jaws open to ``max_opening_m`` and
    close with at most ``grip_force_n`` each at ``finger_speed_m_s``."""

    model: Literal["parallel_jaw"] = "parallel_jaw"
    max_opening_m: PositiveFloat = 0.085
    palm_size_m: tuple[PositiveFloat, PositiveFloat, PositiveFloat] = (0.05, 0.13, 0.06)
    finger_length_m: PositiveFloat = 0.06
    finger_width_m: PositiveFloat = 0.02  # across the closing direction
    finger_thickness_m: PositiveFloat = 0.008  # along the closing direction
    palm_mass_kg: PositiveFloat = 0.6
    finger_mass_kg: PositiveFloat = 0.05
    grip_force_n: PositiveFloat = 40.0
    finger_speed_m_s: PositiveFloat = 0.1
    finger_friction: NonNegFloat = 1.0

    def T_flange_tcp(self) -> np.ndarray:
        """The TCP in the flange frame: on the flange's axis at the fingertips."""
        T = np.eye(4)
        T[2, 3] = self.palm_size_m[2] + self.finger_length_m
        return T


class ParallelJawToolGeometry:
    """The gripper's collision shapes on the flange for the planners' checker: the palm and
    the space the open fingers sweep (one box)."""

    prefix = "pj_"

    def __init__(self, spec: ParallelJawSpec) -> None:
        self.spec = spec

    def parts(self) -> list[ToolPart]:
        """Palm and finger envelope as boxes in the flange frame."""
        s = self.spec
        px, py, pz = s.palm_size_m
        T_palm = np.eye(4)
        T_palm[2, 3] = pz / 2
        T_fingers = np.eye(4)
        T_fingers[2, 3] = pz + s.finger_length_m / 2
        width = s.max_opening_m + 2 * s.finger_thickness_m
        return [
            ToolPart("pj_palm", coal.Box(px, py, pz), T_palm),
            ToolPart("pj_fingers", coal.Box(s.finger_width_m, width, s.finger_length_m), T_fingers),
        ]

    def resized_part(self, open_rad: float) -> tuple[str, coal.CollisionGeometry] | None:
        """The envelope does not follow the opening."""
        return None
