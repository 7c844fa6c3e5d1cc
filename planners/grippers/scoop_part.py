"""A scoop as a part to add to a hand (thesis ch. 6): x̂ = [δx, δy, l, w, γs] — the plate's
centre offset from the hand's top-grasp frame H (m; ``planners.hand_closure.TopGraspHand``), its
length down from the palm and its width (m), its yaw about its own vertical axis (rad; 0: the
plate's normal along H's x)."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import asdict, dataclass

import numpy as np

SCOOP_VARIABLES = ("dx_m", "dy_m", "length_m", "width_m", "yaw_rad")


@dataclass(frozen=True)
class ScoopParams:
    """One scoop, x̂ (units in the names)."""

    dx_m: float
    dy_m: float
    length_m: float
    width_m: float
    yaw_rad: float

    def vector(self) -> np.ndarray:
        """x̂ in the order of ``SCOOP_VARIABLES``."""
        return np.array([getattr(self, k) for k in SCOOP_VARIABLES])

    @classmethod
    def of(cls, v: np.ndarray | Sequence[float]) -> ScoopParams:
        """From x̂ (the first five entries of ``v``)."""
        return cls(*(float(a) for a in list(v)[:5]))

    @classmethod
    def from_mm_deg(cls, row: dict[str, float]) -> ScoopParams:
        """The inverse of ``as_mm_deg`` (a row of a ``design scoops`` output)."""
        return cls(
            row["dx_mm"] / 1e3,
            row["dy_mm"] / 1e3,
            row["l_mm"] / 1e3,
            row["w_mm"] / 1e3,
            math.radians(row["gamma_s_deg"]),
        )

    def as_mm_deg(self) -> dict[str, float]:
        """x̂ as Table 6.1 prints it: mm and degrees."""
        d = asdict(self)
        return {
            "dx_mm": round(d["dx_m"] * 1e3, 1),
            "dy_mm": round(d["dy_m"] * 1e3, 1),
            "l_mm": round(d["length_m"] * 1e3, 1),
            "w_mm": round(d["width_m"] * 1e3, 1),
            "gamma_s_deg": round(math.degrees(d["yaw_rad"]), 1),
        }


ORIGINAL_SSG_SCOOP = ScoopParams(0.050, 0.0, 0.101, 0.070, 0.0)  # the SSG's own (Fig. 6.5a, OS)
