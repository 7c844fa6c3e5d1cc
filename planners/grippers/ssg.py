"""The Soft ScoopGripper (thesis ch. 3) as data: its spec (motors, frames, dimensions) and the
geometry its grasp model uses (m, rad).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Literal

import coal
import numpy as np
from pydantic import Field

from scoopcell.planners.collision import ToolPart
from scoopcell.planners.grippers.scoop_part import ORIGINAL_SSG_SCOOP, ScoopParams
from scoopcell.planners.grippers.scoop_plate_design import ScoopPlateDesign
from scoopcell.planners.hand_closure import DigitChain, TopGraspHand
from scoopcell.planners.specs import (
    NonNegFloat,
    PositiveFloat,
    ServoSpec,
    StrictModel,
    Vec3,
)

PALM_DEPTH_M = 0.03  # the palm block's extent along H's x


class SoftScoopGripperSpec(StrictModel):
    """The SSG: two underactuated fingers (three rigid phalanges on compliant joints, one
    tendon motor flexing both along the synergy), each on a dovetail joint that turns its
    flexion plane, and a flat scoop on a hinge at the palm closed by a second tendon motor.
    Four Dynamixel motors: dovetail right, dovetail left, fingers, scoop."""

    model: Literal["ssg"] = "ssg"
    scoop_length_m: PositiveFloat = 0.101
    scoop_width_m: PositiveFloat = 0.070
    scoop_thickness_m: PositiveFloat = 0.004
    scoop_wedge_length_m: PositiveFloat = 0.02  # the tip is ground to a wedge this long
    scoop_tip_thickness_m: PositiveFloat = 0.0002
    scoop_max_close_rad: Annotated[float, Field(gt=0.0, lt=1.6)] = 0.9
    palm_height_m: PositiveFloat = 0.085  # the extended fingers' underside above the scoop
    finger_offset_m: PositiveFloat = 0.028
    finger_width_m: PositiveFloat = 0.016
    phalanx_lengths_m: tuple[PositiveFloat, PositiveFloat, PositiveFloat] = (0.045, 0.035, 0.030)
    max_flex_rad: Annotated[float, Field(gt=0.0, lt=2.0)] = math.radians(100.0)
    max_dovetail_rad: Annotated[float, Field(gt=0.0, le=math.pi)] = math.radians(120.0)
    flex_effort_per_joint_nm: PositiveFloat = 0.5  # each compliant joint's torque at full effort
    flex_speed_rad_s: PositiveFloat = 1.5  # the tendons reel in slowly (a winch on a horn)
    scoop_speed_rad_s: PositiveFloat = 0.6
    scoop_effort_nm: PositiveFloat = 1.0  # the scoop tendon's hinge torque at full effort
    # the highest finger or scoop effort (fraction of full) the hand's own node accepts
    max_effort: Annotated[float, Field(gt=0.0, le=1.0)] = 1.0
    servo: ServoSpec = ServoSpec(max_speed_rad_s=4.8, stall_torque_nm=4.1)  # XM430-W350 at 12 V
    mount_pitch_rad: Annotated[float, Field(ge=0.0, le=math.pi / 2)] = math.radians(45.0)
    mount_offset_m: Vec3 = (-0.05, 0.0, 0.02)  # the flange from the palm's back top edge, in H
    palm_mass_kg: PositiveFloat = 0.45
    scoop_friction: NonNegFloat = 0.2  # a smooth plate: food slides up its wedge
    finger_friction: NonNegFloat = 1.0
    # a designed plate (thesis ch. 7: holes, and tiles as stiff as the design's finite elements
    # say) instead of the flat rigid one; its width and length are the scoop's
    scoop_design: ScoopPlateDesign | None = None
    # a designed scoop of thesis ch. 6 (``with_scoop_part``): the plate moved across the
    # fingers' gap and turned about the hand's x (the printed adapter's inclined pocket)
    scoop_offset_y_m: Annotated[float, Field(ge=-0.05, le=0.05)] = 0.0
    scoop_roll_rad: Annotated[float, Field(ge=-0.6, le=0.6)] = 0.0

    def with_scoop_part(
        self, part: ScoopParams, original: ScoopParams = ORIGINAL_SSG_SCOOP
    ) -> SoftScoopGripperSpec:
        """This hand with the scoop x̂ = ``part`` (thesis ch. 6) in place of its own: the plate
        l × w; δx farther from H than the ``original`` scoop's puts the plate as much farther
        from the fingers; δy and γs (the top-grasp frame's y and yaw, ``top_grasp_hand``) are
        H's −y offset and a turn about H's x. The scoop's tendon is left as it is, and the
        ch. 6 trials pull it as the ch. 3 grasp does — a departure: the thesis's printed scoops
        hang on a passive hinge. Left open, the original scoop's wall grasps of Exp. 2 held 25
        of 99 against 35 closed (2026-12-24)."""
        return self.model_copy(
            update={
                "scoop_length_m": part.length_m,
                "scoop_width_m": part.width_m,
                "palm_height_m": self.palm_height_m + (part.dx_m - original.dx_m),
                "scoop_offset_y_m": -part.dy_m,
                "scoop_roll_rad": -part.yaw_rad,
            }
        )

    def geometry(self) -> SoftScoopGripperGeometry:
        """The planner's view of the hand (the grasp model of ``planners.scoop_grasp.plan``)."""
        return SoftScoopGripperGeometry(
            scoop_length_m=self.scoop_length_m,
            scoop_width_m=self.scoop_width_m,
            palm_height_m=self.finger_axis_height_m,
            finger_width_m=self.finger_width_m,
            finger_offset_m=self.finger_offset_m,
            phalanx_lengths_m=tuple(self.phalanx_lengths_m),
            max_flex_rad=self.max_flex_rad,
        )

    def top_grasp_hand(self, scoop_offset_m: float = 0.05) -> TopGraspHand:
        """The SSG turned for a top grasp with its scoop hanging down a wall (thesis ch. 6): the
        fingers hang from the palm and flex toward +x, where the scoop hangs; H's origin is
        ``scoop_offset_m`` behind the original scoop (δx = 50 mm in Fig. 6.5a), so the fingers'
        axes are ``finger_axis_height_m`` behind it. The dovetails stay at 0 (the passive
        chapter)."""
        x_fingers = scoop_offset_m - self.finger_axis_height_m
        digits = tuple(
            DigitChain(
                base_m=(x_fingers, side * self.finger_offset_m, 0.0),
                open_direction=(0.0, 0.0, -1.0),
                flex_axis=(0.0, -1.0, 0.0),
                phalanx_lengths_m=tuple(self.phalanx_lengths_m),
                joint_ratios=(1.0,) * len(self.phalanx_lengths_m),
                max_flex_rad=self.max_flex_rad,
            )
            for side in (1.0, -1.0)
        )
        palm = (x_fingers - self.finger_width_m / 2, scoop_offset_m)
        return TopGraspHand("ssg", digits, palm, self.scoop_width_m / 2 + 0.01)

    @property
    def finger_axis_height_m(self) -> float:
        """Height of the fingers' axes (their dovetail and flexion joints) above the scoop."""
        return self.palm_height_m + self.finger_width_m / 2

    @property
    def palm_block_height_m(self) -> float:
        """Height of the palm block above the scoop (fingers mount on its top)."""
        return self.palm_height_m + 0.03

    def T_flange_hand(self) -> np.ndarray:
        """H in F. A bracket holds the palm behind and above the flange's axis, pitched by
        ``mount_pitch_rad``: with the scoop flat, the flange's z axis points forward and down
        at that angle (the wrist stays above the table); at 0, H's x is F's z."""
        c, s = math.cos(self.mount_pitch_rad), math.sin(self.mount_pitch_rad)
        R_hand_flange = np.array([[s, 0.0, c], [0.0, -1.0, 0.0], [c, 0.0, -s]])  # columns: F's axes in H
        back = -self.scoop_length_m / 2 - PALM_DEPTH_M
        p_hand_flange = np.array([back, 0.0, self.palm_block_height_m]) + np.asarray(self.mount_offset_m)
        T_hand_flange = np.eye(4)
        T_hand_flange[:3, :3] = R_hand_flange
        T_hand_flange[:3, 3] = p_hand_flange
        return np.linalg.inv(T_hand_flange)

    def T_flange_tcp(self) -> np.ndarray:
        """The TCP (= H) in the flange frame."""
        return self.T_flange_hand()


@dataclass(frozen=True)
class SoftScoopGripperGeometry:
    """The SSG's dimensions (m, rad). Scoop as the thesis's original one (101 × 70 mm)."""

    scoop_length_m: float = 0.101
    scoop_width_m: float = 0.070
    palm_height_m: float = 0.085  # the fingers' axes above the scoop
    finger_offset_m: float = 0.028  # |y| of each finger's base
    finger_width_m: float = 0.016  # a phalanx's thickness
    phalanx_lengths_m: tuple[float, ...] = (0.045, 0.035, 0.030)
    max_flex_rad: float = math.radians(100.0)
    flex_steps: int = 48
    points_per_phalanx: int = 5
    scoop_grid: tuple[int, int] = (24, 16)
    foot_height_m: float = 0.008  # the part of the object the scoop's 4 mm edge can strike
    edge_margin_m: float = 0.005  # of the scoop's width, the tip's corners
    tip_first_tolerance_m: float = 0.005
    support_margin_m: float = 0.01

    @property
    def finger_length_m(self) -> float:
        """The length of one finger."""
        return float(sum(self.phalanx_lengths_m))


@dataclass(frozen=True)
class SsgToolGeometry:
    """The Soft ScoopGripper's collision shapes on the flange (a ``ToolGeometry``): its palm and
    a box around its extended fingers. The scoop plate itself is left out on purpose: the scoop
    grasp slides it on the table or a wall (a contact move, bounded by force, not by geometry).
    Its envelope does not depend on an opening."""

    g: SoftScoopGripperSpec
    prefix: str = "ssg_"

    def parts(self) -> list[ToolPart]:
        """The palm (1 cm above the scoop) and the fingers' box, flange frame."""
        g = self.g
        T_fh = g.T_flange_hand()
        L, W = g.scoop_length_m, g.scoop_width_m
        hb = g.palm_block_height_m
        T_palm, T_fingers = np.eye(4), np.eye(4)
        T_palm[:3, 3] = (-L / 2 - PALM_DEPTH_M / 2, 0.0, hb / 2 + 0.01)
        finger = sum(g.phalanx_lengths_m)
        T_fingers[:3, 3] = (-L / 2 + finger / 2, 0.0, g.finger_axis_height_m)
        return [
            ToolPart("ssg_palm", coal.Box(PALM_DEPTH_M, W + 0.02, hb - 0.02), T_fh @ T_palm),
            ToolPart(
                "ssg_fingers",
                coal.Box(finger, 2 * g.finger_offset_m + g.finger_width_m, g.finger_width_m),
                T_fh @ T_fingers,
            ),
        ]

    def resized_part(self, open_rad: float) -> tuple[str, coal.CollisionGeometry] | None:
        """Nothing of the SSG's envelope follows an opening."""
        return None
