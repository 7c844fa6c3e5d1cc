"""Shared geometry of the cell's static parts, used by the simulation and the collision checker."""

from __future__ import annotations

import math

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.planners.specs import ContainerSpec


def container_boxes(
    spec: ContainerSpec, segments: int = 20
) -> list[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """The container as boxes (half extents, centre, quaternion xyzw) in its own floor frame.

    The floor frame has its origin at the centre of the inner floor, z up.
    """
    ft, wt, wh = spec.floor_thickness_m, spec.wall_thickness_m, spec.wall_height_m
    boxes: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    ident = np.array([0.0, 0.0, 0.0, 1.0])
    if spec.kind == "box":
        assert spec.inner_size_m is not None
        sx, sy = spec.inner_size_m
        boxes.append((np.array([sx / 2 + wt, sy / 2 + wt, ft / 2]), np.array([0.0, 0.0, -ft / 2]), ident))
        for sgn in (-1.0, 1.0):
            boxes.append(
                (
                    np.array([wt / 2, sy / 2 + wt, wh / 2]),
                    np.array([sgn * (sx / 2 + wt / 2), 0.0, wh / 2]),
                    ident,
                )
            )
            boxes.append(
                (np.array([sx / 2, wt / 2, wh / 2]), np.array([0.0, sgn * (sy / 2 + wt / 2), wh / 2]), ident)
            )
        return boxes
    assert spec.inner_diameter_m is not None
    r0 = spec.inner_diameter_m / 2
    r1 = (spec.top_diameter_m or spec.inner_diameter_m) / 2
    flare = math.atan2(r1 - r0, wh)
    slant = math.hypot(r1 - r0, wh)
    r_floor = r0 + wt
    boxes.append((np.array([r_floor, r_floor, ft / 2]), np.array([0.0, 0.0, -ft / 2]), ident))
    for i in range(segments):
        phi = 2 * math.pi * i / segments
        r_mid = (r0 + r1) / 2 + (wt / 2) * math.cos(flare)
        chord = 2 * ((r0 + r1) / 2 + wt) * math.tan(math.pi / segments) + 0.002
        centre = np.array([r_mid * math.cos(phi), r_mid * math.sin(phi), wh / 2])
        # Intrinsic: turned to its bearing, then tilted about its own chord (outward at the top).
        q = Rotation.from_euler("ZY", [phi, flare]).as_quat()
        boxes.append((np.array([wt / 2, chord / 2, slant / 2]), centre, q))
    return boxes
