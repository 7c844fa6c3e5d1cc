"""A designed scoop plate (``SoftScoopGripperSpec.scoop_design``, thesis ch. 7) as URDF links.

The scoop link becomes the rigid carrier: the wedge tip (a convex mesh, as the flat plate's) and
the kept cells of the strip at the hinge. The rest of the plate is tiles, each a link fixed to the
carrier whose collision shapes are its kept cells (merged into few boxes, so the holes are real
holes), and whose contact stiffness (``tile_contact_stiffness``) is the design's finite-element
stiffness at that tile: an object pressing on a tile where material was removed sinks further.
The scoop link's frame, as the flat plate's: the hinge at x = 0, x to the tip, the width along
y (centred), the top face at z = 0; frame S of the design maps to it as x_link = y_S,
y_link = x_S − width/2.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

from scoopcell.planners.grippers.scoop_plate_design import ScoopPlateDesign, merged_boxes
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec

TILE_PREFIX = "ssg_scoop_tile_"
ABS_DENSITY_KG_M3 = 1040.0
TILE_DAMPING_RATIO = 1.0  # of the contact spring, for a 0.1 kg object on it
OBJECT_MASS_FOR_DAMPING_KG = 0.1


def tip_wedge_mesh(spec: SoftScoopGripperSpec) -> trimesh.Trimesh:
    """The wedge at the tip alone, scoop link frame: the top slopes from 0 to the tip's thickness."""
    L, W, t = spec.scoop_length_m, spec.scoop_width_m, spec.scoop_thickness_m
    w0 = L - spec.scoop_wedge_length_m
    tip = -t + spec.scoop_tip_thickness_m
    pts = [p for y in (-W / 2, W / 2) for p in ((w0, y, 0.0), (w0, y, -t), (L, y, tip), (L, y, -t))]
    hull: trimesh.Trimesh = trimesh.convex.convex_hull(np.asarray(pts))
    return hull


def _boxes_xml(
    boxes: list[tuple[float, float, float, float]], spec: SoftScoopGripperSpec, rgba: str, name: str
) -> str:
    t, W = spec.scoop_thickness_m, spec.scoop_width_m
    out = []
    for k, (x0, x1, y0, y1) in enumerate(boxes):
        geom = f'<geometry><box size="{y1 - y0:.6f} {x1 - x0:.6f} {t:.6f}"/></geometry>'
        origin = f'<origin xyz="{(y0 + y1) / 2:.6f} {(x0 + x1) / 2 - W / 2:.6f} {-t / 2:.6f}"/>'
        # one material name per visual: PyBullet's URDF parser fails on a name repeated in a link
        out.append(
            f'<visual>{origin}{geom}<material name="{name}_m{k}"><color rgba="{rgba}"/></material></visual>'
        )
        out.append(f"<collision>{origin}{geom}</collision>")
    return "\n".join(out)


def box_inertial_xml(
    mass_kg: float, centre: tuple[float, float, float], size: tuple[float, float, float]
) -> str:
    """A box's ``<inertial>`` (kg, m; each moment at least 1e-6 kg·m²) centred at ``centre``."""
    x, y, z = size
    moments = [max(mass_kg * (a * a + b * b) / 12, 1e-6) for a, b in ((y, z), (x, z), (x, y))]
    return (
        f'<inertial><mass value="{mass_kg:.6f}"/><origin xyz="{centre[0]:.6f} {centre[1]:.6f} {centre[2]:.6f}"/>'
        f'<inertia ixx="{moments[0]:.3e}" ixy="0" ixz="0" iyy="{moments[1]:.3e}" iyz="0" izz="{moments[2]:.3e}"/></inertial>'
    )


HINGE_STRIP_LINK = "ssg_scoop_hinge_strip"


def tile_names(design: ScoopPlateDesign, spec: SoftScoopGripperSpec) -> dict[str, float | None]:
    """The plate's links besides the carrier: the hinge strip (rigid: None) when it has material,
    then each tile link that has material, with its stiffness (N/m)."""
    kept = design.kept()
    out: dict[str, float | None] = {}
    if merged_boxes(kept, design.element_size_m, 0.0, design.hinge_strip_m):
        out[HINGE_STRIP_LINK] = None
    for r, c, x0, x1, y0, y1 in design.tile_bounds_m(spec.scoop_length_m, spec.scoop_width_m):
        if merged_boxes(kept, design.element_size_m, y0, y1, x0, x1) and design.tile_stiffness_n_m[r][c] > 0:
            out[f"{TILE_PREFIX}{r}_{c}"] = float(design.tile_stiffness_n_m[r][c])
    return out


def tile_contact_stiffness(stiffness_n_m: float) -> tuple[float, float]:
    """A tile's contact stiffness (N/m) and damping (N·s/m) for PyBullet."""
    damping = 2 * TILE_DAMPING_RATIO * np.sqrt(stiffness_n_m * OBJECT_MASS_FOR_DAMPING_KG)
    return stiffness_n_m, float(damping)


def designed_scoop_xml(spec: SoftScoopGripperSpec, tip_mesh: Path, link: str, rgba: str) -> str:
    """The carrier link ``link`` and its tile links with their fixed joints."""
    design = spec.scoop_design
    if design is None:
        raise ValueError("the spec has no scoop design")
    L, W, t = spec.scoop_length_m, spec.scoop_width_m, spec.scoop_thickness_m
    kept, h = design.kept(), design.element_size_m
    tip_geom = f'<geometry><mesh filename="{tip_mesh}"/></geometry>'
    carrier = (
        f'<link name="{link}"><visual><origin xyz="0 0 0"/>{tip_geom}<material name="{link}_m"><color rgba="{rgba}"/></material></visual>'
        f'<collision><origin xyz="0 0 0"/>{tip_geom}</collision>\n'
        f"{box_inertial_xml(0.03, (L - spec.scoop_wedge_length_m / 2, 0.0, -t / 2), (L, W, t))}</link>"
    )
    parts = [carrier]
    bounds = {
        f"{TILE_PREFIX}{r}_{c}": (x0, x1, y0, y1) for r, c, x0, x1, y0, y1 in design.tile_bounds_m(L, W)
    }
    bounds[HINGE_STRIP_LINK] = (0.0, W, 0.0, design.hinge_strip_m)
    for name in tile_names(design, spec):
        x0, x1, y0, y1 = bounds[name]
        boxes = merged_boxes(kept, h, y0, y1, x0, x1)
        area = sum((b[1] - b[0]) * (b[3] - b[2]) for b in boxes)
        mass = max(area * t * ABS_DENSITY_KG_M3, 1e-3)
        centre = ((y0 + y1) / 2, (x0 + x1) / 2 - W / 2, -t / 2)
        parts.append(
            f'<link name="{name}">\n{_boxes_xml(boxes, spec, rgba, name)}\n{box_inertial_xml(mass, centre, (y1 - y0, x1 - x0, t))}</link>\n'
            f'<joint name="{name}_fixed" type="fixed"><parent link="{link}"/><child link="{name}"/><origin xyz="0 0 0"/></joint>'
        )
    # one element per line: Bullet's URDF reader failed on some designs' single long line
    return "\n".join(parts)
