"""A random menu of tray food drawn from a seed: ``scoopcell trials ... --menu random:N``.

Each item's shape family (sphere, box, cylinder, disc) is drawn uniformly, then its sizes,
density, friction, softness and colour from ranges of common tray food: spheres 15–40 mm
across, boxes 10–35 mm tall and up to 100 mm long, rolls 12–30 mm thick and 20–80 mm long,
slices 3–10 mm thick and 30–60 mm across; density 0.8–1.1 g/cm³; friction 0.35–1.1; damage
force 4–30 N and contact stiffness 2–20 kN/m (log-uniform: soft food is as common as firm),
damping as the items file's food has it at that stiffness; a saturated food colour (hue
any, saturation 0.35–0.9, value 0.35–0.9). The mass follows from the volume and density.
"""

from __future__ import annotations

import colorsys
import math
from typing import Any

import numpy as np

FAMILIES = ("sphere", "box", "cylinder", "disc")


def _uniform(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(rng.uniform(lo, hi))


def _log_uniform(rng: np.random.Generator, lo: float, hi: float) -> float:
    return float(math.exp(rng.uniform(math.log(lo), math.log(hi))))


def _shape(family: str, rng: np.random.Generator) -> tuple[dict[str, Any], float]:
    """The shape fields of one item (m) and its volume (m³)."""
    if family == "sphere":
        r = _uniform(rng, 0.0075, 0.020)
        return {"shape": "sphere", "radius_m": round(r, 4)}, 4 / 3 * math.pi * r**3
    if family == "box":
        h = _uniform(rng, 0.010, 0.035)
        w = _uniform(rng, max(h, 0.012), 0.040)
        length = _log_uniform(rng, w, 0.100)
        size = [round(length, 4), round(w, 4), round(h, 4)]
        return {"shape": "box", "size_m": size}, length * w * h
    if family == "cylinder":
        r = _uniform(rng, 0.006, 0.015)
        length = _uniform(rng, max(0.020, 2.2 * r), 0.080)
        return {
            "shape": "cylinder",
            "radius_m": round(r, 4),
            "length_m": round(length, 4),
        }, math.pi * r * r * length
    r = _uniform(rng, 0.015, 0.030)
    t = _uniform(rng, 0.003, 0.010)
    shape = {
        "shape": "disc",
        "radius_m": round(r, 4),
        "thickness_m": round(t, 4),
        "edge_radius_m": round(t / 5, 4),
    }
    return shape, math.pi * r * r * t


def random_item(rng: np.random.Generator) -> dict[str, Any]:
    """One item of the items file's schema, drawn as the module says."""
    family = FAMILIES[int(rng.integers(len(FAMILIES)))]
    shape, volume_m3 = _shape(family, rng)
    density_kg_m3 = _uniform(rng, 800.0, 1100.0)
    damage_n = _log_uniform(rng, 4.0, 30.0)
    stiffness = _log_uniform(rng, 2000.0, 20000.0)
    rolls = family in ("sphere", "cylinder")
    r, g, b = colorsys.hsv_to_rgb(_uniform(rng, 0, 1), _uniform(rng, 0.35, 0.9), _uniform(rng, 0.35, 0.9))
    return {
        **shape,
        "mass_kg": round(max(volume_m3 * density_kg_m3, 0.001), 4),
        "lateral_friction": round(_uniform(rng, 0.35, 1.1), 3),
        "rolling_friction": round(_log_uniform(rng, 0.0005, 0.005) if rolls else 0.0005, 5),
        "spinning_friction": 0.0005,
        "compliance": {
            "contact_stiffness_n_m": round(stiffness, 1),
            # the items file's food: 20 N·s/m at 3 kN/m, 50 at 20 kN/m
            "contact_damping_n_s_m": round(15.0 + 0.0018 * stiffness, 1),
            "damage_force_n": round(damage_n, 2),
        },
        "colour_rgb": [round(255 * c) for c in (r, g, b)],
        "source": f"random menu item ({family})",
    }


def random_menu(n: int, seed: int) -> dict[str, Any]:
    """An items file's content with ``n`` items drawn from ``seed`` (``random_01`` …)."""
    if n < 1:
        raise ValueError(f"a random menu needs at least one item, got {n}")
    rng = np.random.default_rng(seed)
    return {"items": {f"random_{k + 1:02d}": random_item(rng) for k in range(n)}}


def parse_menu(text: str) -> int:
    """The N of ``random:N``; ValueError saying what is expected otherwise."""
    kind, _, count = text.partition(":")
    if kind != "random" or not count.isdigit() or int(count) < 1:
        raise ValueError(f"--menu: expected random:N with N ≥ 1, got {text!r}")
    return int(count)
