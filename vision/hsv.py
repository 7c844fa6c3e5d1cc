"""HSV colour ranges: an item's colour, or a surface (a container floor) to remove as background."""

from __future__ import annotations

import colorsys
from dataclasses import dataclass


@dataclass(frozen=True)
class HsvRange:
    """An OpenCV HSV range (H in 0..179, S and V in 0..255), inclusive."""

    low: tuple[int, int, int]
    high: tuple[int, int, int]

    @classmethod
    def around_rgb(
        cls, rgb: tuple[int, int, int], hue_tol: int = 10, min_sat: int = 60, min_val: int = 40
    ) -> HsvRange:
        """A range around an item's nominal colour: ±``hue_tol`` in hue, any shade above minima."""
        h, _, _ = colorsys.rgb_to_hsv(*(c / 255.0 for c in rgb))
        hc = round(h * 179)
        return cls((max(hc - hue_tol, 0), min_sat, min_val), (min(hc + hue_tol, 179), 255, 255))

    @classmethod
    def for_surface(cls, rgb: tuple[float, float, float], sat_tol: int = 60, shade: float = 0.6) -> HsvRange:
        """A background range for a surface of colour ``rgb`` (0..1): its hue (any hue when it is
        nearly grey), saturation up to ``sat_tol`` above its own, and any shade down to
        ``shade`` × its brightness (walls and shadows are darker than the lit floor)."""
        h, s, v = colorsys.rgb_to_hsv(*rgb)
        s255, v255 = round(s * 255), round(v * 255)
        lo_v = max(round(shade * v255), 0)
        if s255 < 40:
            return cls((0, 0, lo_v), (179, min(s255 + sat_tol, 255), 255))
        hc = round(h * 179)
        return cls(
            (max(hc - 12, 0), max(s255 - sat_tol, 0), lo_v),
            (min(hc + 12, 179), min(s255 + sat_tol, 255), 255),
        )
