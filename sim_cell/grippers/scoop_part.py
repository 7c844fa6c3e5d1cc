"""A designed scoop (thesis ch. 6.2.4) as a part: from x̂ = [δx, δy, l, w, γs]
(``planners.scoop_design.scoop_params.ScoopParams``), a vertical plate of l × w hanging from the
palm, its lower edge ground to a wedge, on a passive hinge at its top edge, and the adapter that
holds the hinge on the palm at (δx, δy) turned by γs. Generated as a mesh (trimesh) and URDF
links to hang under any hand's palm link whose frame is the top-grasp frame H (z up, the scoop
at +x; ``planners.hand_closure.TopGraspHand``).

Frames: the adapter's frame A is H moved to (δx, δy, 0) and turned by γs about z; the plate's
frame P (the hinge) coincides with A at a zero hinge angle: the plate's inner face (toward the
hand) is P's x = 0 plane, the plate spans y ∈ [−w/2, w/2] and z ∈ [−l, 0] and is t thick toward
+x. The hinge turns about y; "passive" means no motor of its own: the hand's backend holds it
with a weak position servo (the printed hinge's spring), and contacts push it.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import trimesh

from scoopcell.planners.grippers.scoop_part import ScoopParams
from scoopcell.sim_cell.grippers.ssg_designed_scoop import box_inertial_xml


def scoop_plate_mesh(
    params: ScoopParams, thickness_m: float = 0.004, wedge_m: float = 0.015, tip_m: float = 0.0005
) -> trimesh.Trimesh:
    """The plate in P: a box of w × l × t whose last ``wedge_m`` before the lower edge thins
    from t to ``tip_m`` on its inner side (toward the hand and the object it holds), its outer
    face (+x) flat to the edge: the edge slides down a wall with its flat face on it and its
    bevel pushes the object off the wall."""
    w, length, t = params.width_m, params.length_m, thickness_m
    wedge = min(wedge_m, length / 2)
    pts = []
    for y in (-w / 2, w / 2):
        pts += [(0.0, y, 0.0), (t, y, 0.0), (0.0, y, -length + wedge), (t, y, -length + wedge)]
        pts += [(t - tip_m, y, -length), (t, y, -length)]
    return trimesh.convex.convex_hull(np.asarray(pts))


def scoop_part_xml(
    params: ScoopParams,
    parent_link: str,
    mesh_path: Path,
    prefix: str = "scoop",
    thickness_m: float = 0.004,
    density_kg_m3: float = 1040.0,  # ABS
    rgba: str = "0.2 0.45 0.9 1",
    hinge_range_rad: tuple[float, float] = (-0.5, 0.5),
) -> str:
    """The adapter (fixed to ``parent_link`` at (δx, δy, 0), turned by γs) and the plate on its
    hinge (``<prefix>_hinge``, about P's y, within ``hinge_range_rad``: negative swings the lower
    edge out, positive in toward the hand), as URDF elements."""
    mass = density_kg_m3 * params.width_m * params.length_m * thickness_m
    adapter = f"{prefix}_adapter"
    plate = f"{prefix}_plate"
    geom = f'<geometry><mesh filename="{mesh_path}"/></geometry>'
    return (
        f'<link name="{adapter}">{box_inertial_xml(0.01, (0.0, 0.0, 0.0), (0.01, 0.02, 0.01))}</link>\n'
        f'<joint name="{prefix}_mount" type="fixed"><parent link="{parent_link}"/><child link="{adapter}"/>'
        f'<origin xyz="{params.dx_m:.5f} {params.dy_m:.5f} 0" rpy="0 0 {params.yaw_rad:.5f}"/></joint>\n'
        f'<link name="{plate}"><visual>{geom}<material name="{plate}_m"><color rgba="{rgba}"/></material></visual>'
        f"<collision>{geom}</collision>\n"
        f"{box_inertial_xml(mass, (thickness_m / 2, 0.0, -params.length_m / 2), (thickness_m, params.width_m, params.length_m))}</link>\n"
        f'<joint name="{prefix}_hinge" type="revolute"><parent link="{adapter}"/><child link="{plate}"/>'
        f'<origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="{hinge_range_rad[0]:.4f}" upper="{hinge_range_rad[1]:.4f}" effort="5" velocity="5"/></joint>'
    )


def write_scoop_mesh(params: ScoopParams, mesh_dir: Path, name: str, thickness_m: float = 0.004) -> Path:
    """The plate's mesh as ``<mesh_dir>/<name>.obj``, written atomically."""
    mesh_dir.mkdir(parents=True, exist_ok=True)
    path = mesh_dir / f"{name}.obj"
    tmp = mesh_dir / f".{name}.{os.getpid()}.obj"
    scoop_plate_mesh(params, thickness_m).export(tmp)
    tmp.replace(path)
    return path


def write_scoop_part_urdf(path: Path, params: ScoopParams, thickness_m: float = 0.004) -> Path:
    """The part alone (a root ``scoop_base`` standing for the palm), for inspection and tests."""
    mesh = write_scoop_mesh(params, path.parent, path.stem + "_plate", thickness_m)
    tiny = '<inertial><mass value="0.001"/><inertia ixx="1e-8" ixy="0" ixz="0" iyy="1e-8" iyz="0" izz="1e-8"/></inertial>'
    text = f'<robot name="scoop_part">\n<link name="scoop_base">{tiny}</link>\n{scoop_part_xml(params, "scoop_base", mesh, thickness_m=thickness_m)}</robot>'
    tmp = path.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
    return path
