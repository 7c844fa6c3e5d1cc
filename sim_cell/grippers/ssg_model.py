"""Generates the Soft ScoopGripper (thesis ch. 3) as URDF links, from a ``SoftScoopGripperSpec``.

Frame ``H`` of the hand (see ``planners.scoop_grasp.bench_spec``): x from the palm toward the scoop
tip, z up from the scoop. Links: the palm (a block at x < −L/2); the scoop — a flat plate,
its tip ground to a wedge (a mesh), on a hinge at the palm's foot (about −y: positive lifts
the tip toward the fingers, the scoop tendon's closing); two fingers, each on a dovetail
joint about x at the palm's top at y = ±b, carrying three rigid phalanges on flexion joints
about the dovetail-turned y axis. The tendon is not a cable: one motor drives every flexion
joint of both fingers to the same angle (the synergy), each joint with its own torque limit
(the compliant joint), so a phalanx that meets the object stops while the others go on —
the underactuated closure. Four actuated groups, as the four Dynamixel motors: two
dovetails, the fingers' flexion, the scoop.
"""

from __future__ import annotations

import os
from pathlib import Path

import numpy as np
import trimesh
from scipy.spatial.transform import Rotation

from scoopcell.planners.grippers.ssg import PALM_DEPTH_M, SoftScoopGripperSpec
from scoopcell.sim_cell.grippers.dsg_model import GripperUrdfParts
from scoopcell.sim_cell.grippers.ssg_designed_scoop import designed_scoop_xml, tip_wedge_mesh

DOVETAIL_JOINTS = ("ssg_dovetail_r", "ssg_dovetail_l")
SCOOP_JOINT = "ssg_scoop_hinge"
SCOOP_LINK = "ssg_scoop"
PALM_LINK = "ssg_palm"
TCP_LINK = "ssg_tcp"
FINGER_SIDES = ("r", "l")


def flexion_joints(side: str, spec: SoftScoopGripperSpec) -> list[str]:
    """The flexion joints of the ``r`` or ``l`` finger, base first."""
    return [f"ssg_flex_{side}{k}" for k in range(1, len(spec.phalanx_lengths_m) + 1)]


def phalanx_links(side: str, spec: SoftScoopGripperSpec) -> list[str]:
    """The phalanx links of the ``r`` or ``l`` finger, base first."""
    return [f"ssg_phalanx_{side}{k}" for k in range(1, len(spec.phalanx_lengths_m) + 1)]


def _inertia(mass_kg: float, size: tuple[float, float, float], floor: float = 1e-5) -> str:
    """A box's inertia (kg·m²), each moment at least ``floor``: the light phalanges of true
    inertia (~1e-6) make PyBullet's position servos ring."""
    x, y, z = size
    ixx, iyy, izz = (max(mass_kg * (a * a + b * b) / 12, floor) for a, b in ((y, z), (x, z), (x, y)))
    return f'<inertia ixx="{ixx:.3e}" ixy="0" ixz="0" iyy="{iyy:.3e}" iyz="0" izz="{izz:.3e}"/>'


def _link(
    name: str,
    size: tuple[float, float, float],
    xyz: tuple[float, float, float],
    mass_kg: float,
    rgba: str,
    mesh: Path | None = None,
) -> str:
    geom = (
        f'<geometry><mesh filename="{mesh}"/></geometry>'
        if mesh is not None
        else f'<geometry><box size="{size[0]} {size[1]} {size[2]}"/></geometry>'
    )
    shape_origin = (
        '<origin xyz="0 0 0"/>' if mesh is not None else f'<origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}"/>'
    )
    return (
        f'<link name="{name}"><visual>{shape_origin}{geom}<material name="{name}_m"><color rgba="{rgba}"/></material></visual>'
        f"<collision>{shape_origin}{geom}</collision>"
        f'<inertial><mass value="{mass_kg}"/><origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}"/>{_inertia(mass_kg, size)}</inertial></link>'
    )


def _joint(
    name: str,
    parent: str,
    child: str,
    xyz: tuple[float, float, float],
    axis: str,
    lo: float,
    hi: float,
    effort: float,
    velocity: float,
    roll_rad: float = 0.0,
) -> str:
    rpy = f' rpy="{roll_rad} 0 0"' if roll_rad else ""
    return (
        f'<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}"{rpy}/><axis xyz="{axis}"/>'
        f'<limit lower="{lo}" upper="{hi}" effort="{effort}" velocity="{velocity}"/>'
        "</joint>"
    )


def scoop_plate_mesh(spec: SoftScoopGripperSpec) -> trimesh.Trimesh:
    """The scoop plate in its hinge frame (hinge at x = 0): flat top face z = 0 up to the
    wedge, bottom z = −t; over the last ``scoop_wedge_length_m`` the top slopes down to the
    tip's thickness, like a spatula, so the tip slides under what it meets."""
    L, W, t = spec.scoop_length_m, spec.scoop_width_m, spec.scoop_thickness_m
    w0 = L - spec.scoop_wedge_length_m
    tip = -t + spec.scoop_tip_thickness_m
    pts = []
    for y in (-W / 2, W / 2):
        pts += [(0.0, y, 0.0), (0.0, y, -t), (w0, y, 0.0), (w0, y, -t), (L, y, tip), (L, y, -t)]
    return trimesh.convex.convex_hull(np.asarray(pts))


def hand_links_xml(spec: SoftScoopGripperSpec, scoop_mesh: Path | None) -> str:
    """The hand's links and joints, rooted at ``ssg_palm`` whose frame is H. Without a mesh
    the scoop is a plain box plate."""
    L, W, t = spec.scoop_length_m, spec.scoop_width_m, spec.scoop_thickness_m
    hb = spec.palm_block_height_m
    servo = spec.servo
    parts = [
        _link(
            PALM_LINK,
            (PALM_DEPTH_M, W + 0.02, hb),
            (-L / 2 - PALM_DEPTH_M / 2, 0.0, hb / 2),
            spec.palm_mass_kg,
            "0.3 0.3 0.35 1",
        ),
        (
            _link(SCOOP_LINK, (L, W, t), (L / 2, 0.0, -t / 2), 0.05, "0.9 0.6 0.1 1", scoop_mesh)
            if spec.scoop_design is None or scoop_mesh is None
            else designed_scoop_xml(spec, scoop_mesh, SCOOP_LINK, "0.9 0.6 0.1 1")
        ),
        _joint(
            SCOOP_JOINT,
            PALM_LINK,
            SCOOP_LINK,
            (-L / 2, spec.scoop_offset_y_m, 0.0),
            "0 -1 0",
            0.0,
            spec.scoop_max_close_rad,
            spec.scoop_effort_nm,
            servo.max_speed_rad_s,
            roll_rad=spec.scoop_roll_rad,
        ),
    ]
    w = spec.finger_width_m
    for side, y, joint in (
        ("r", spec.finger_offset_m, DOVETAIL_JOINTS[0]),
        ("l", -spec.finger_offset_m, DOVETAIL_JOINTS[1]),
    ):
        mount = f"ssg_mount_{side}"
        parts.append(_link(mount, (0.01, 0.01, 0.01), (0.0, 0.0, 0.0), 0.01, "0.2 0.2 0.2 1"))
        parts.append(
            _joint(
                joint,
                PALM_LINK,
                mount,
                (-L / 2, y, spec.finger_axis_height_m),
                "1 0 0",
                -spec.max_dovetail_rad,
                spec.max_dovetail_rad,
                servo.stall_torque_nm,
                servo.max_speed_rad_s,
            )
        )
        parent = mount
        lengths = spec.phalanx_lengths_m
        for k, (name, link, length) in enumerate(
            zip(flexion_joints(side, spec), phalanx_links(side, spec), lengths, strict=True)
        ):
            parts.append(_link(link, (length, w, w), (length / 2, 0.0, 0.0), 0.02, "0.95 0.95 0.95 1"))
            offset = 0.0 if k == 0 else lengths[k - 1]
            parts.append(
                _joint(
                    name,
                    parent,
                    link,
                    (offset, 0.0, 0.0),
                    "0 1 0",
                    0.0,
                    spec.max_flex_rad,
                    spec.flex_effort_per_joint_nm,
                    servo.max_speed_rad_s,
                )
            )
            parent = link
    return "\n".join(parts)


def _write_scoop_mesh(spec: SoftScoopGripperSpec, mesh_dir: Path) -> Path:
    mesh_dir.mkdir(parents=True, exist_ok=True)
    # a designed plate's carrier has the wedge tip alone (its tiles are boxes)
    stem = "ssg_scoop_plate" if spec.scoop_design is None else "ssg_scoop_tip"
    path = mesh_dir / f"{stem}.obj"
    tmp = mesh_dir / f".{stem}.{os.getpid()}.obj"  # another process may be loading it
    (scoop_plate_mesh(spec) if spec.scoop_design is None else tip_wedge_mesh(spec)).export(tmp)
    tmp.replace(path)
    return path


def ssg_urdf_parts(spec: SoftScoopGripperSpec, mesh_dir: Path) -> GripperUrdfParts:
    """The SSG to bolt on an arm's flange: root ``ssg_base`` at the flange frame, the hand at
    ``T_flange_hand``, and the TCP link (= H)."""
    mesh = _write_scoop_mesh(spec, mesh_dir)
    T = spec.T_flange_hand()
    x, y, z = (float(v) for v in T[:3, 3])
    r, p, yw = (float(v) for v in Rotation.from_matrix(T[:3, :3]).as_euler("xyz"))
    tiny = '<inertial><mass value="0.001"/><inertia ixx="1e-8" ixy="0" ixz="0" iyy="1e-8" iyz="0" izz="1e-8"/></inertial>'
    xml = (
        f'<link name="ssg_base">{tiny}</link>'
        f'<joint name="ssg_base_to_palm" type="fixed"><parent link="ssg_base"/><child link="{PALM_LINK}"/>'
        f'<origin xyz="{x:.6f} {y:.6f} {z:.6f}" rpy="{r:.6f} {p:.6f} {yw:.6f}"/></joint>'
        f"{hand_links_xml(spec, mesh)}"
        f'<joint name="ssg_tcp_joint" type="fixed"><parent link="{PALM_LINK}"/><child link="{TCP_LINK}"/>'
        f'<origin xyz="0 0 0"/></joint><link name="{TCP_LINK}">{tiny}</link>'
    )
    return GripperUrdfParts(root_link="ssg_base", xml=xml)


def write_ssg_urdf(path: Path, spec: SoftScoopGripperSpec | None = None) -> Path:
    """The hand alone as a robot (root ``ssg_palm``), written atomically; returns its path."""
    spec = spec or SoftScoopGripperSpec()
    mesh = _write_scoop_mesh(spec, path.parent)
    text = f'<robot name="soft_scoop_gripper">{hand_links_xml(spec, mesh)}</robot>'
    tmp = path.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(text, encoding="utf-8")
    tmp.replace(path)
    return path
