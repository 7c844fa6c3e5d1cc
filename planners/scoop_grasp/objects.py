"""The eleven objects of thesis Table 3.3 (Experiments 1 and 2) as meshes generated here with
trimesh, with their listed sizes (m) and masses (kg).

Shapes (all convex, resting on z = 0, centred on the z axis): banana — a capsule 36 × 190 mm
lying along x; apple — a sphere of 75 mm; toy dolphin — an ellipsoid 80 × 200 × 90 mm; spring
clamp, pasta pack, gelatin box — boxes of their sizes; metal mug — a cylinder Ø80 × 82 mm;
metal bowl — a truncated cone Ø159 mm at the rim, Ø80 mm at the foot, 53 mm high; screwdriver —
a cylinder Ø31 × 215 mm lying along x; chips can — a cylinder Ø75 × 250 mm standing; plastic
funnel — a truncated cone Ø125 mm at the rim, Ø25 mm at the spout, 115 mm high, resting on
its rim (the thesis does not say how it lay; a funnel does not stay up on its 25 mm spout).
The hollow objects (mug, bowl, funnel) are their convex hulls: the grasp analysis needs only
the outside.

The primitives roll far more freely than the real things (an apple has flat spots, a banana
is bent, a screwdriver has a handle): in the simulation every object gets a rolling
resistance with a lever of 5 mm (``rolling_friction_m``, PyBullet's rolling friction).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cache

import numpy as np
import trimesh


@dataclass(frozen=True)
class GraspObject:
    """One object of Table 3.3."""

    name: str
    mass_kg: float
    size_mm: tuple[float, ...]  # as the table lists it
    mesh: trimesh.Trimesh  # in the object frame: resting on z = 0, centred on the z axis
    rolling_friction_m: float = 0.005  # the lever of its rolling resistance (see module doc)


def _frustum(r_bottom_m: float, r_top_m: float, h_m: float, sections: int = 20) -> trimesh.Trimesh:
    a = np.linspace(0.0, 2 * np.pi, sections, endpoint=False)
    ring = np.stack([np.cos(a), np.sin(a)], 1)
    pts = np.vstack(
        [np.c_[ring * r_bottom_m, np.zeros(sections)], np.c_[ring * r_top_m, np.full(sections, h_m)]]
    )
    hull: trimesh.Trimesh = trimesh.convex.convex_hull(pts)
    return hull


def _rest(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """Centred on the z axis, its lowest point on z = 0."""
    lo, hi = mesh.bounds
    mesh = mesh.copy()
    mesh.apply_translation([-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, -lo[2]])
    return mesh


def _lying(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """A shape built along z, laid along x."""
    laid: trimesh.Trimesh = mesh.copy().apply_transform(
        trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0])
    )
    return laid


@cache
def grasp_objects() -> dict[str, GraspObject]:
    """The Table 3.3 objects by name (built once per process)."""
    mm = 1e-3
    specs = [
        (
            "banana",
            0.066,
            (36, 190),
            _lying(trimesh.creation.capsule(height=(190 - 36) * mm, radius=18 * mm, count=[10, 10])),
        ),
        ("apple", 0.068, (75,), trimesh.creation.icosphere(subdivisions=2, radius=37.5 * mm)),
        (
            "toy_dolphin",
            0.084,
            (80, 200, 90),
            trimesh.creation.icosphere(subdivisions=2, radius=1.0).apply_scale([40 * mm, 100 * mm, 45 * mm]),
        ),
        ("spring_clamp", 0.059, (90, 115, 27), trimesh.creation.box([90 * mm, 115 * mm, 27 * mm])),
        ("pasta_pack", 0.510, (65, 114, 182), trimesh.creation.box([65 * mm, 114 * mm, 182 * mm])),
        (
            "metal_mug",
            0.118,
            (80, 82),
            trimesh.creation.cylinder(radius=40 * mm, height=82 * mm, sections=20),
        ),
        ("metal_bowl", 0.147, (159, 53), _frustum(40 * mm, 79.5 * mm, 53 * mm)),
        ("gelatin_box", 0.097, (28, 85, 73), trimesh.creation.box([28 * mm, 85 * mm, 73 * mm])),
        (
            "screwdriver",
            0.0984,
            (31, 215),
            _lying(trimesh.creation.cylinder(radius=15.5 * mm, height=215 * mm, sections=16)),
        ),
        (
            "chips_can",
            0.205,
            (75, 250),
            trimesh.creation.cylinder(radius=37.5 * mm, height=250 * mm, sections=20),
        ),
        ("plastic_funnel", 0.021, (125, 115), _frustum(62.5 * mm, 12.5 * mm, 115 * mm)),
    ]
    return {name: GraspObject(name, mass, size, _rest(mesh)) for name, mass, size, mesh in specs}
