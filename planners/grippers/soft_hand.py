"""A simplified Pisa/IIT SoftHand (Catalano et al. 2014; thesis ch. 6) as data: a palm, four
fingers of three rigid phalanges and a thumb of two, each phalanx on one flexion joint, all
driven by one adaptive synergy — one tendon target σ, joint j of a digit at ``ratio_j · σ``
with its own stiffness, so a digit that meets the object stops while the others go on
wrapping. What it simplifies: the real hand's rolling-contact joints (Hillberry joints held by
elastic ligaments) are pin joints here, abduction and the thumb's opposition are fixed (the
thumb sits on the palm's +x side, opposite the fingers, turned toward them), the tendon's
friction and routing are one ratio per joint, and the palm takes a scoop on an adapter at
any (δx, δy). Units: m, rad, kg, N·m; frame H as ``planners.hand_closure.TopGraspHand``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated

import coal
import numpy as np
from pydantic import Field

from scoopcell.planners.collision import ToolPart
from scoopcell.planners.hand_closure import DigitChain, TopGraspHand
from scoopcell.planners.specs import PositiveFloat, StrictModel, Vec3


class SoftHandDigit(StrictModel):
    """One digit: its base on the palm's underside (H, m), the side it closes toward (+1: +x,
    −1: −x), the phalanges (m, base first) and each joint's synergy ratio."""

    name: Annotated[str, Field(pattern=r"^[a-z0-9_]+$")]
    base_m: Vec3
    closes_toward: Annotated[int, Field(ge=-1, le=1)]
    phalanx_lengths_m: tuple[PositiveFloat, ...]
    joint_ratios: tuple[PositiveFloat, ...]
    splay_rad: float = 0.2  # the open digit leans away from the side it closes toward (< 0: toward it)


def _default_digits() -> tuple[SoftHandDigit, ...]:
    fingers = tuple(
        SoftHandDigit(
            name=name,
            base_m=(-0.045, y, 0.0),
            closes_toward=1,
            phalanx_lengths_m=lengths,
            joint_ratios=(1.0, 0.9, 0.8),
        )
        for name, y, lengths in (
            ("index", 0.033, (0.045, 0.027, 0.022)),
            ("middle", 0.011, (0.048, 0.030, 0.024)),
            ("ring", -0.011, (0.045, 0.028, 0.022)),
            ("little", -0.033, (0.038, 0.022, 0.020)),
        )
    )
    # the thumb, abducted and turned toward the palm as the real hand's is when open, leans in
    # under it: pressed on an object's top it folds inward onto it (its ligaments are weak,
    # ``open_hold_nm``) instead of propping the hand up
    thumb = SoftHandDigit(
        name="thumb",
        base_m=(0.045, -0.020, 0.0),
        closes_toward=-1,
        phalanx_lengths_m=(0.045, 0.032),
        joint_ratios=(1.0, 0.9),
        splay_rad=-0.5,
    )
    return (*fingers, thumb)


class SoftHandSpec(StrictModel):
    """The simplified SoftHand (see the module doc)."""

    palm_x_m: tuple[float, float] = (-0.050, 0.050)
    palm_half_width_m: PositiveFloat = 0.045
    palm_thickness_m: PositiveFloat = 0.03
    phalanx_width_m: PositiveFloat = 0.018
    digits: tuple[SoftHandDigit, ...] = Field(default_factory=_default_digits)
    max_synergy_rad: Annotated[float, Field(gt=0.0, lt=2.5)] = math.radians(90.0)
    joint_stiffness_nm_rad: PositiveFloat = 0.6  # each joint's elastic ligament, about its synergy target
    synergy_effort_nm: PositiveFloat = 1.2  # the tendon's torque at one joint at full effort
    # with the tendon slack only the ligaments hold a digit straight: a digit coming down on
    # the object bends out of the way (a few newtons at its tip) instead of holding the hand up
    open_hold_nm: PositiveFloat = 0.05
    synergy_speed_rad_s: PositiveFloat = 1.2
    palm_mass_kg: PositiveFloat = 0.35
    phalanx_mass_kg: PositiveFloat = 0.012
    friction: Annotated[float, Field(ge=0.0)] = 1.0
    # a scoop hangs from a sprung hinge: the pocket on its back (thesis Fig. 6.5c) stops it at
    # ``scoop_stop_rad`` (rad about the hinge; 0 vertical, < 0 its lower edge out toward the
    # plate's outer face), the spring pulls it toward ``scoop_spring_rad`` beyond the stop, so
    # it rests on the stop preloaded: pushed in by the wall it slides down, it presses its edge
    # on it (held only at the stop, unloaded, the edge barely presses and the orange of
    # Experiment 3 was dropped); pushed out by the object it holds, it does not give
    scoop_stop_rad: Annotated[float, Field(ge=-0.4, le=0.4)] = 0.0
    scoop_spring_rad: Annotated[float, Field(ge=-0.4, le=0.4)] = -0.1
    mount_length_m: PositiveFloat = 0.05  # the wrist adapter, flange to the palm's back

    def T_flange_hand(self) -> np.ndarray:
        """H in the flange frame F: the palm's back on the adapter, its underside (H's origin)
        ``mount_length_m`` + the palm's thickness out along F's z, H's z pointing back at the
        flange (a palm facing down hangs under a flange pointing down), H's x along F's x."""
        T = np.diag([1.0, -1.0, -1.0, 1.0])
        T[2, 3] = self.mount_length_m + self.palm_thickness_m
        return T

    def open_reach_m(self) -> float:
        """How far below the palm the open digits reach (m)."""
        return self.top_grasp_hand().open_reach_m()

    def top_grasp_hand(self) -> TopGraspHand:
        """The hand for the quasi-static top-grasp model: each digit hanging down when open,
        leaning out by its splay, flexing toward the side it closes toward."""
        chains = []
        for d in self.digits:
            s = float(d.closes_toward) or 1.0
            lean = math.sin(d.splay_rad)
            chains.append(
                DigitChain(
                    base_m=d.base_m,
                    open_direction=(-s * lean, 0.0, -math.cos(d.splay_rad)),
                    flex_axis=(0.0, -s, 0.0),
                    phalanx_lengths_m=tuple(d.phalanx_lengths_m),
                    joint_ratios=tuple(d.joint_ratios),
                    max_flex_rad=self.max_synergy_rad,
                )
            )
        return TopGraspHand("softhand", tuple(chains), self.palm_x_m, self.palm_half_width_m)


@dataclass(frozen=True)
class SoftHandToolGeometry:
    """The SoftHand's collision shapes on the flange (a ``ToolGeometry``): the adapter and the
    palm. The digits (and a scoop) are left out, as the SSG's scoop is: they are closed on the
    object and slid along a wall by contact moves, and the grasp planner keeps them out of the
    wall (``planners.scoop_design.bare_top_grasp``)."""

    g: SoftHandSpec
    prefix: str = "softhand_"

    def parts(self) -> list[ToolPart]:
        """The adapter (a 6 cm square) and the palm box, flange frame."""
        g = self.g
        x0, x1 = g.palm_x_m
        T_palm = g.T_flange_hand()
        T_palm[:3, 3] += T_palm[:3, :3] @ np.array([(x0 + x1) / 2, 0.0, g.palm_thickness_m / 2])
        T_adapter = np.eye(4)
        T_adapter[2, 3] = g.mount_length_m / 2
        return [
            ToolPart("softhand_adapter", coal.Box(0.06, 0.06, g.mount_length_m), T_adapter),
            ToolPart("softhand_palm", coal.Box(x1 - x0, 2 * g.palm_half_width_m, g.palm_thickness_m), T_palm),
        ]

    def resized_part(self, open_rad: float) -> tuple[str, coal.CollisionGeometry] | None:
        """Nothing of the envelope follows the synergy."""
        return None
