"""Generates the Double-Scoop Gripper as URDF links and trimesh meshes.

Geometry (gripper frame ``G`` = the flange frame, z along the pipe, away from the arm):

- a rigid pipe on the flange, the motor housing at its root and a palm at its end;
- two opposing fingers, pivoting about y at ``x = ±pivot_offset`` under the palm. Each finger is
  a rigid yoke (the proximal phalanx, flexed by its tendon motor) carrying, on a compliant hinge
  at the scoop's outer edge, a rigid scoop: a flat plate chamfered into a thin wedge at its
  leading edge, with soft walls on its three other sides. Closed, the two plates form one flat
  plate whose underside centre is the TCP;
- the palm camera at the palm's centre, looking along +z.

The compliant hinge only lets the scoop tip lift (toward the palm), against a spring and a hard
stop at flat: pressed on a floor, the tip rides on it while the finger closes, and a load on the
closed plate sits on the stop instead of bending it.
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import trimesh

from scoopcell.planners.grippers.dsg import DoubleScoopGripperSpec

CAMERA_LINK = "dsg_camera"
TCP_LINK = "dsg_tcp"
FINGER_JOINTS = ("dsg_finger_r_joint", "dsg_finger_l_joint")
HINGE_JOINTS = ("dsg_scoop_r_hinge", "dsg_scoop_l_hinge")
SCOOP_LINKS = ("dsg_scoop_r", "dsg_scoop_l")
TIP_GAP_M = 0.001
_TINY_INERTIAL = '<inertial><mass value="0.001"/><inertia ixx="1e-8" ixy="0" ixz="0" iyy="1e-8" iyz="0" izz="1e-8"/></inertial>'


@dataclass(frozen=True)
class GripperUrdfParts:
    """URDF text of the gripper's links and joints (no ``<robot>`` wrapper), rooted at ``root_link``."""

    root_link: str
    xml: str


def _box_inertia(mass_kg: float, size_m: tuple[float, float, float]) -> str:
    x, y, z = size_m
    ixx = mass_kg * (y * y + z * z) / 12.0
    iyy = mass_kg * (x * x + z * z) / 12.0
    izz = mass_kg * (x * x + y * y) / 12.0
    return f'<inertia ixx="{ixx:.3e}" ixy="0" ixz="0" iyy="{iyy:.3e}" iyz="0" izz="{izz:.3e}"/>'


def _box(
    xyz: tuple[float, float, float],
    size: tuple[float, float, float],
    rpy=(0.0, 0.0, 0.0),
    rgba="0.2 0.4 0.8 1",
) -> str:
    o = f'<origin xyz="{xyz[0]:.5f} {xyz[1]:.5f} {xyz[2]:.5f}" rpy="{rpy[0]:.5f} {rpy[1]:.5f} {rpy[2]:.5f}"/>'
    g = f'<geometry><box size="{size[0]:.5f} {size[1]:.5f} {size[2]:.5f}"/></geometry>'
    return (
        f'<visual>{o}{g}<material name="m"><color rgba="{rgba}"/></material></visual>'
        f"<collision>{o}{g}</collision>"
    )


def wedge_plate_mesh(spec: DoubleScoopGripperSpec) -> trimesh.Trimesh:
    """The scoop plate in its hinge frame: x from −depth (tip) to 0 (outer edge), z up = −z.

    Bottom face flat at z = 0; the top face at z = −thickness, chamfered over the wedge length
    down to the tip thickness at the leading edge. Convex, so it is its own collision hull.
    """
    d, w, t = spec.scoop_depth_m, spec.scoop_width_m, spec.scoop_thickness_m
    wl, tt = spec.scoop_wedge_length_m, spec.scoop_tip_thickness_m
    hw = w / 2.0
    pts = []
    for y in (-hw, hw):
        pts += [(-d, y, 0.0), (0.0, y, 0.0), (0.0, y, -t), (-d + wl, y, -t), (-d, y, -tt)]
    return trimesh.convex.convex_hull(np.array(pts))


def wedge_plate_steps(
    spec: DoubleScoopGripperSpec, steps: int = 3
) -> list[tuple[float, float, float, float]]:
    """The wedge plate's collision as a staircase of flat boxes in its hinge frame, each as
    (centre x, centre z, length along x, thickness) (m): the lowest runs the plate's full depth
    at the tip thickness, each one above starts farther back along the chamfer. Bullet pads a
    convex mesh with a 1 mm margin (the 0.4 mm tip would meet food as a 2.4 mm rounded bumper,
    and the plate would float 1 mm above a floor); a box's margin lies inside its faces."""
    d, t = spec.scoop_depth_m, spec.scoop_thickness_m
    wl, tt = spec.scoop_wedge_length_m, spec.scoop_tip_thickness_m
    out = [(-d / 2, -tt / 2, d, tt)]
    layer = (t - tt) / (steps - 1)
    for k in range(1, steps):
        start = -d + wl * k / (steps - 1)  # where the chamfer reaches this layer's bottom
        z0 = tt + layer * (k - 1)
        out.append((start / 2, -(z0 + layer / 2), -start, layer))
    return out


def _finger_xml(spec: DoubleScoopGripperSpec, side: str, mesh_path: Path, pivot_z_m: float) -> str:
    """One finger (yoke + scoop) as URDF; ``side`` 'r' is at +x, 'l' is the same turned by π about z."""
    w_piv = spec.pivot_offset_m
    L = spec.finger_drop_m
    d, W = spec.scoop_depth_m, spec.scoop_width_m
    x_out = TIP_GAP_M + d  # outer edge of the plate, closed, in G
    hinge = (x_out - w_piv, 0.0, L)  # hinge in the pivot frame
    yaw = 0.0 if side == "r" else math.pi
    sign = 1.0 if side == "r" else -1.0
    # The yoke: an axle under the palm and two side bars from it down to the hinge.
    bar_len = math.hypot(hinge[0], hinge[2])
    bar_pitch = math.atan2(hinge[0], hinge[2])
    bar_t = 0.004
    bar_y = W / 2.0 + bar_t / 2.0 + 0.002
    yoke_mass = 0.03
    yoke = "".join(
        _box((hinge[0] / 2, s * bar_y, hinge[2] / 2), (bar_t, bar_t, bar_len), (0.0, bar_pitch, 0.0))
        for s in (-1.0, 1.0)
    ) + _box((0.0, 0.0, 0.0), (0.008, W + 4 * bar_t, 0.008))
    # The scoop: wedge plate (mesh) and soft walls on the outer edge and both sides.
    t, wh = spec.scoop_thickness_m, spec.wall_height_m
    wall_t = spec.wall_thickness_m
    side_len = d - 0.0005
    walls = _box((-wall_t / 2, 0.0, -(t + wh / 2)), (wall_t, W, wh), rgba="0.9 0.5 0.1 1") + "".join(
        _box(
            (-side_len / 2, s * (W / 2 - wall_t / 2), -(t + wh / 2)),
            (side_len, wall_t, wh),
            rgba="0.9 0.5 0.1 1",
        )
        for s in (-1.0, 1.0)
    )
    mesh = f'<geometry><mesh filename="{mesh_path}"/></geometry>'
    plate = (
        f'<visual><origin xyz="0 0 0"/>{mesh}<material name="p"><color rgba="0.85 0.85 0.9 1"/></material></visual>'
        + "".join(
            f'<collision><origin xyz="{x:.5f} 0 {z:.5f}"/><geometry><box size="{sx:.5f} {W:.5f} {sz:.5f}"/></geometry></collision>'
            for x, z, sx, sz in wedge_plate_steps(spec)
        )
    )
    scoop_mass = 0.04
    k = spec.hinge_stiffness_nm_per_rad
    return f"""
  <joint name="dsg_finger_{side}_joint" type="revolute">
    <parent link="dsg_base"/><child link="dsg_finger_{side}"/>
    <origin xyz="{sign * w_piv:.5f} 0 {pivot_z_m:.5f}" rpy="0 0 {yaw:.6f}"/>
    <axis xyz="0 1 0"/>
    <limit lower="0" upper="{spec.max_open_rad:.5f}" effort="{spec.servo.stall_torque_nm / spec.tendon_ratio:.4f}"
           velocity="{spec.servo.max_speed_rad_s * spec.tendon_ratio:.4f}"/>
    <dynamics damping="0.01" friction="0.0"/>
  </joint>
  <link name="dsg_finger_{side}">
    <inertial><origin xyz="{hinge[0] / 2:.5f} 0 {hinge[2] / 2:.5f}"/><mass value="{yoke_mass}"/>
      {_box_inertia(yoke_mass, (0.01, W, L))}</inertial>
    {yoke}
  </link>
  <joint name="dsg_scoop_{side}_hinge" type="revolute">
    <parent link="dsg_finger_{side}"/><child link="dsg_scoop_{side}"/>
    <origin xyz="{hinge[0]:.5f} 0 {hinge[2]:.5f}"/>
    <axis xyz="0 -1 0"/>
    <limit lower="0" upper="{spec.hinge_max_deflection_rad:.5f}" effort="{10 * k:.4f}" velocity="20"/>
    <dynamics damping="0.002" friction="0.0"/>
  </joint>
  <link name="dsg_scoop_{side}">
    <inertial><origin xyz="{-d / 2:.5f} 0 {-t:.5f}"/><mass value="{scoop_mass}"/>
      {_box_inertia(scoop_mass, (d, W, 0.01))}</inertial>
    {plate}
    {walls}
  </link>"""


def gripper_urdf_parts(spec: DoubleScoopGripperSpec, mesh_dir: Path) -> GripperUrdfParts:
    """The DSG's links and joints as URDF, writing its meshes into ``mesh_dir``.

    The root link ``dsg_base`` has its frame at the flange. Masses: pipe, palm and the two
    motors (2 × 77 g MX-28AT) make up ``mass_kg`` less the fingers.
    """
    mesh_dir.mkdir(parents=True, exist_ok=True)
    mesh_path = mesh_dir / "dsg_scoop_plate.obj"
    # Written to a private temp name and renamed: another process may be loading this file.
    tmp = mesh_dir / f".dsg_scoop_plate.{os.getpid()}.obj"
    wedge_plate_mesh(spec).export(tmp)
    tmp.replace(mesh_path)
    pl, pr, pt = spec.pipe_length_m, spec.pipe_radius_m, spec.palm_thickness_m
    palm_size = (2 * spec.pivot_offset_m + 0.03, spec.scoop_width_m + 0.02, pt)
    base_mass = max(spec.mass_kg - 2 * (0.03 + 0.04), 0.05)
    pipe = (
        f'<visual><origin xyz="0 0 {pl / 2:.5f}"/><geometry><cylinder radius="{pr}" length="{pl}"/></geometry>'
        f'<material name="pipe"><color rgba="0.8 0.8 0.8 1"/></material></visual>'
        f'<collision><origin xyz="0 0 {pl / 2:.5f}"/><geometry><cylinder radius="{pr}" length="{pl}"/></geometry></collision>'
    )
    housing = _box((0.0, 0.0, 0.025), (0.09, 0.07, 0.05), rgba="0.15 0.15 0.15 1")
    palm = _box((0.0, 0.0, pl + pt / 2), palm_size, rgba="0.3 0.3 0.35 1")
    pivot_z = pl + pt
    tcp_z = spec.tcp_offset_m
    xml = f"""
  <link name="dsg_base">
    <inertial><origin xyz="0 0 {pl / 3:.5f}"/><mass value="{base_mass:.4f}"/>
      {_box_inertia(base_mass, (0.08, 0.08, pl))}</inertial>
    {pipe}
    {housing}
    {palm}
  </link>
  <joint name="dsg_camera_joint" type="fixed">
    <parent link="dsg_base"/><child link="{CAMERA_LINK}"/>
    <origin xyz="0 0 {spec.camera_offset_m:.5f}"/>
  </joint>
  <link name="{CAMERA_LINK}">{_TINY_INERTIAL}</link>
  <joint name="dsg_tcp_joint" type="fixed">
    <parent link="dsg_base"/><child link="{TCP_LINK}"/>
    <origin xyz="0 0 {tcp_z:.5f}"/>
  </joint>
  <link name="{TCP_LINK}">{_TINY_INERTIAL}</link>
  {_finger_xml(spec, "r", mesh_path, pivot_z)}
  {_finger_xml(spec, "l", mesh_path, pivot_z)}
"""
    return GripperUrdfParts(root_link="dsg_base", xml=xml)
