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
from typing import Annotated

from pydantic import Field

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
    splay_rad: float = 0.2  # the open digit leans away from the side it closes toward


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
    thumb = SoftHandDigit(
        name="thumb",
        base_m=(0.045, -0.020, 0.0),
        closes_toward=-1,
        phalanx_lengths_m=(0.045, 0.032),
        joint_ratios=(1.0, 0.9),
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
    synergy_speed_rad_s: PositiveFloat = 1.2
    palm_mass_kg: PositiveFloat = 0.35
    phalanx_mass_kg: PositiveFloat = 0.012
    friction: Annotated[float, Field(ge=0.0)] = 1.0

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
