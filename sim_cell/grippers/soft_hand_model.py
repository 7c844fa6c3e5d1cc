"""Generates the simplified Pisa/IIT SoftHand (``planners.grippers.soft_hand``) as URDF links,
optionally with a designed scoop on its palm (``sim_cell.grippers.scoop_part``).

Frame H is the palm link's (``softhand_palm``): origin at the centre of the palm's underside,
z up, the thumb's side at +x. Every digit is a chain of box phalanges on revolute joints about
its flexion axis; at zero flexion each hangs along its open direction (down, leaning out by its
splay), and every link frame stays parallel to H, so a joint's axis is the digit's flexion axis.
"""

from __future__ import annotations

import math
import os
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.planners.grippers.scoop_part import ScoopParams
from scoopcell.planners.grippers.soft_hand import SoftHandDigit, SoftHandSpec
from scoopcell.sim_cell.grippers.dsg_model import GripperUrdfParts
from scoopcell.sim_cell.grippers.scoop_part import scoop_part_xml, write_scoop_mesh

PALM_LINK = "softhand_palm"
BASE_LINK = "softhand_base"
SCOOP_PREFIX = "softhand_scoop"


def joint_names(digit: SoftHandDigit) -> list[str]:
    """The flexion joints of ``digit``, base first."""
    return [f"softhand_{digit.name}_j{k}" for k in range(1, len(digit.phalanx_lengths_m) + 1)]


def phalanx_link_names(digit: SoftHandDigit) -> list[str]:
    """The phalanx links of ``digit``, base first."""
    return [f"softhand_{digit.name}_p{k}" for k in range(1, len(digit.phalanx_lengths_m) + 1)]


def _box_link(
    name: str, size: tuple[float, float, float], xyz: np.ndarray, pitch: float, mass: float, rgba: str
) -> str:
    x, y, z = size
    ixx, iyy, izz = (max(mass * (a * a + b * b) / 12, 1e-5) for a, b in ((y, z), (x, z), (x, y)))
    o = f'<origin xyz="{xyz[0]:.5f} {xyz[1]:.5f} {xyz[2]:.5f}" rpy="0 {pitch:.5f} 0"/>'
    g = f'<geometry><box size="{x:.5f} {y:.5f} {z:.5f}"/></geometry>'
    return (
        f'<link name="{name}"><visual>{o}{g}<material name="{name}_m"><color rgba="{rgba}"/></material></visual>'
        f"<collision>{o}{g}</collision>\n"
        f'<inertial><mass value="{mass}"/>{o}<inertia ixx="{ixx:.3e}" ixy="0" ixz="0" iyy="{iyy:.3e}" iyz="0" izz="{izz:.3e}"/></inertial></link>'
    )


def _digit_xml(spec: SoftHandSpec, d: SoftHandDigit) -> str:
    side = float(d.closes_toward) or 1.0
    direction = np.array([-side * math.sin(d.splay_rad), 0.0, -math.cos(d.splay_rad)])
    pitch = side * d.splay_rad  # a box's z turned onto the open direction (either sense)
    parent, origin = PALM_LINK, np.asarray(d.base_m, dtype=float)
    xml = []
    for joint, link, length in zip(joint_names(d), phalanx_link_names(d), d.phalanx_lengths_m, strict=True):
        w = spec.phalanx_width_m
        xml.append(
            f'<joint name="{joint}" type="revolute"><parent link="{parent}"/><child link="{link}"/>'
            f'<origin xyz="{origin[0]:.5f} {origin[1]:.5f} {origin[2]:.5f}"/><axis xyz="0 {-side:.0f} 0"/>'
            f'<limit lower="-0.1" upper="{spec.max_synergy_rad * 1.5:.4f}" effort="{spec.synergy_effort_nm}" '
            f'velocity="{spec.synergy_speed_rad_s * 2}"/></joint>'
        )
        xml.append(
            _box_link(
                link, (w, w, length), direction * length / 2, pitch, spec.phalanx_mass_kg, "0.95 0.8 0.2 1"
            )
        )
        parent, origin = link, direction * length
    return "\n".join(xml)


def soft_hand_links_xml(
    spec: SoftHandSpec, scoop: ScoopParams | None = None, mesh_dir: Path | None = None
) -> str:
    """The palm, the digits and (when ``scoop`` is given) the scoop on its adapter, rooted at
    ``softhand_palm``; the scoop's mesh goes into ``mesh_dir``."""
    x0, x1 = spec.palm_x_m
    size = (x1 - x0, 2 * spec.palm_half_width_m, spec.palm_thickness_m)
    centre = np.array([(x0 + x1) / 2, 0.0, spec.palm_thickness_m / 2])
    xml = [_box_link(PALM_LINK, size, centre, 0.0, spec.palm_mass_kg, "0.2 0.2 0.2 1")]
    xml += [_digit_xml(spec, d) for d in spec.digits]
    if scoop is not None:
        if mesh_dir is None:
            raise ValueError("a scoop needs a folder for its mesh")
        mesh = write_scoop_mesh(scoop, mesh_dir, f"{SCOOP_PREFIX}_plate")
        # the printed pocket is the hinge's outward stop: the plate swings in, not out past it
        hinge = (spec.scoop_stop_rad, 0.5)
        xml.append(scoop_part_xml(scoop, PALM_LINK, mesh, prefix=SCOOP_PREFIX, hinge_range_rad=hinge))
    return "\n".join(xml)


def write_soft_hand_urdf(
    path: Path, spec: SoftHandSpec | None = None, scoop: ScoopParams | None = None
) -> Path:
    """The hand alone as a robot (root ``softhand_palm``), written atomically; returns its path."""
    spec = spec or SoftHandSpec()
    # one element per line: PyBullet's URDF reader fails on very long lines
    text = f'<robot name="pisa_iit_softhand">\n{soft_hand_links_xml(spec, scoop, path.parent)}\n</robot>\n'
    tmp = path.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
    return path


def soft_hand_urdf_parts(spec: SoftHandSpec, scoop: ScoopParams | None, mesh_dir: Path) -> GripperUrdfParts:
    """The hand (with ``scoop`` on its palm, if given) to bolt on an arm's flange: root
    ``softhand_base`` at the flange frame, the adapter, the palm at ``T_flange_hand`` (its link
    frame is H, the TCP)."""
    T = spec.T_flange_hand()
    x, y, z = (float(v) for v in T[:3, 3])
    r, p, yw = (float(v) for v in Rotation.from_matrix(T[:3, :3]).as_euler("xyz"))
    a = spec.mount_length_m
    adapter = _box_link(BASE_LINK, (0.06, 0.06, a), np.array([0.0, 0.0, a / 2]), 0.0, 0.1, "0.3 0.3 0.3 1")
    xml = (
        f"{adapter}\n"
        f'<joint name="softhand_mount" type="fixed"><parent link="{BASE_LINK}"/><child link="{PALM_LINK}"/>'
        f'<origin xyz="{x:.6f} {y:.6f} {z:.6f}" rpy="{r:.6f} {p:.6f} {yw:.6f}"/></joint>\n'
        f"{soft_hand_links_xml(spec, scoop, mesh_dir)}"
    )
    return GripperUrdfParts(root_link=BASE_LINK, xml=xml)
