"""Generates the parallel-jaw gripper (``planners.grippers.parallel_jaw``) as URDF links: a
palm block on the flange and two finger plates on prismatic joints along the palm's y axis,
each opening from 0 (touching the centre line) to half the maximum opening."""

from __future__ import annotations

from pathlib import Path

from scoopcell.planners.grippers.parallel_jaw import ParallelJawSpec
from scoopcell.sim_cell.grippers.dsg_model import GripperUrdfParts

FINGER_JOINTS = ("pj_finger_joint_r", "pj_finger_joint_l")
FINGER_LINKS = ("pj_finger_r", "pj_finger_l")
PALM_LINK = "pj_palm"
TCP_LINK = "pj_tcp"


def _box_link(
    name: str, size: tuple[float, float, float], xyz: tuple[float, float, float], mass_kg: float, rgba: str
) -> str:
    x, y, z = size
    i = [max(mass_kg * (a * a + b * b) / 12, 1e-5) for a, b in ((y, z), (x, z), (x, y))]
    geom = f'<geometry><box size="{x} {y} {z}"/></geometry>'
    origin = f'<origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}"/>'
    return (
        f'<link name="{name}"><visual>{origin}{geom}<material name="{name}_m"><color rgba="{rgba}"/></material></visual>'
        f"<collision>{origin}{geom}</collision>"
        f'<inertial><mass value="{mass_kg}"/>{origin}'
        f'<inertia ixx="{i[0]:.3e}" ixy="0" ixz="0" iyy="{i[1]:.3e}" iyz="0" izz="{i[2]:.3e}"/></inertial></link>'
    )


def parallel_jaw_urdf_parts(spec: ParallelJawSpec, mesh_dir: Path) -> GripperUrdfParts:
    """The gripper to bolt on an arm's flange: root ``pj_base`` at the flange frame, the palm
    below it along the flange's z, the fingers hanging from the palm and the TCP link at the
    fingertips (``ParallelJawSpec.T_flange_tcp``). ``mesh_dir`` is unused (boxes only)."""
    del mesh_dir
    px, py, pz = spec.palm_size_m
    L, w, t = spec.finger_length_m, spec.finger_width_m, spec.finger_thickness_m
    half = spec.max_opening_m / 2
    xml = [
        '<link name="pj_base"><inertial><mass value="0.01"/><inertia ixx="1e-6" ixy="0" ixz="0" iyy="1e-6" iyz="0" izz="1e-6"/></inertial></link>',
        _box_link(PALM_LINK, (px, py, pz), (0.0, 0.0, pz / 2), spec.palm_mass_kg, "0.3 0.3 0.35 1"),
        f'<joint name="pj_base_to_palm" type="fixed"><parent link="pj_base"/><child link="{PALM_LINK}"/><origin xyz="0 0 0"/></joint>',
    ]
    for link, joint, sign in (
        (FINGER_LINKS[0], FINGER_JOINTS[0], 1.0),
        (FINGER_LINKS[1], FINGER_JOINTS[1], -1.0),
    ):
        # the finger's inner face at the joint's value from the centre line
        xml.append(
            _box_link(link, (w, t, L), (0.0, sign * t / 2, L / 2), spec.finger_mass_kg, "0.85 0.85 0.85 1")
        )
        xml.append(
            f'<joint name="{joint}" type="prismatic"><parent link="{PALM_LINK}"/><child link="{link}"/>'
            f'<origin xyz="0 0 {pz}"/><axis xyz="0 {sign} 0"/>'
            f'<limit lower="0" upper="{half}" effort="{spec.grip_force_n}" velocity="{spec.finger_speed_m_s}"/></joint>'
        )
    xml.append(
        f'<link name="{TCP_LINK}"><inertial><mass value="0.001"/><inertia ixx="1e-7" ixy="0" ixz="0" iyy="1e-7" iyz="0" izz="1e-7"/></inertial></link>'
    )
    xml.append(
        f'<joint name="pj_tcp_joint" type="fixed"><parent link="{PALM_LINK}"/><child link="{TCP_LINK}"/><origin xyz="0 0 {pz + L}"/></joint>'
    )
    return GripperUrdfParts("pj_base", "\n".join(xml))
