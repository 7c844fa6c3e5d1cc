"""Generates the Soft ScoopGripper (thesis ch. 3) as a URDF of boxes, with the dimensions of
``planners.scoop_grasp.SoftScoopGripperGeometry``.

Frame ``H`` of the hand: x from the palm toward the scoop tip, z up from the scoop. Links: the
palm (a block at x < −L/2); the scoop — a flat plate on a hinge at the palm's foot (about y;
positive lifts the tip toward the fingers, the second tendon motor's closing); two fingers,
each on a dovetail joint about x at the palm, 85 mm above the scoop at y = ±28 mm, carrying
three rigid phalanges on flexion joints (about the dovetail-turned y axis). The tendon is not
a cable here: one position-controlled motor per finger drives all three flexion joints to the
same angle (the synergy), each joint with a force limit, so a phalanx that meets the object
stops while the others go on — the underactuated closure. Four actuated groups, as the four
Dynamixel motors: two dovetails, the fingers' flexion, the scoop.

Only the hand is generated here; mounting it on the iiwa/UR5 of the cell, its motors' device
backend and the grasp behavior are not built yet.
"""

from __future__ import annotations

from pathlib import Path

from planners.scoop_grasp import SoftScoopGripperGeometry

DOVETAIL_JOINTS = ("ssg_dovetail_r", "ssg_dovetail_l")
SCOOP_JOINT = "ssg_scoop_hinge"


def flexion_joints(side: str, geometry: SoftScoopGripperGeometry) -> list[str]:
    """The flexion joints of the ``r`` or ``l`` finger, base first."""
    return [f"ssg_flex_{side}{k}" for k in range(1, len(geometry.phalanx_lengths_m) + 1)]


def _link(
    name: str, size: tuple[float, float, float], xyz: tuple[float, float, float], mass_kg: float, rgba: str
) -> str:
    box = f'<geometry><box size="{size[0]} {size[1]} {size[2]}"/></geometry>'
    origin = f'<origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}"/>'
    return (
        f'<link name="{name}"><visual>{origin}{box}<material name="{name}_m"><color rgba="{rgba}"/></material></visual>'
        f"<collision>{origin}{box}</collision>"
        f'<inertial><mass value="{mass_kg}"/>{origin}<inertia ixx="1e-5" ixy="0" ixz="0" iyy="1e-5" iyz="0" izz="1e-5"/></inertial></link>'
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
) -> str:
    return (
        f'<joint name="{name}" type="revolute"><parent link="{parent}"/><child link="{child}"/>'
        f'<origin xyz="{xyz[0]} {xyz[1]} {xyz[2]}"/><axis xyz="{axis}"/>'
        f'<limit lower="{lo}" upper="{hi}" effort="{effort}" velocity="6"/></joint>'
    )


def ssg_urdf(geometry: SoftScoopGripperGeometry | None = None) -> str:
    """The hand's URDF text (root link ``ssg_palm``, frame H at the scoop's centre)."""
    g = geometry or SoftScoopGripperGeometry()
    L, W, h = g.scoop_length_m, g.scoop_width_m, g.palm_height_m
    t = 0.004  # plate thickness
    parts = ['<robot name="soft_scoop_gripper">']
    parts.append(
        _link(
            "ssg_palm",
            (0.03, W + 0.02, h + 0.03),
            (-L / 2 - 0.015, 0.0, (h + 0.03) / 2),
            0.3,
            "0.3 0.3 0.35 1",
        )
    )
    # The scoop hinges at the palm's foot; its plate's top face is z = 0 of H when flat.
    parts.append(_link("ssg_scoop", (L, W, t), (L / 2, 0.0, -t / 2), 0.05, "0.9 0.6 0.1 1"))
    parts.append(_joint(SCOOP_JOINT, "ssg_palm", "ssg_scoop", (-L / 2, 0.0, 0.0), "0 -1 0", 0.0, 0.9, 2.0))
    w = 0.016  # phalanx width and thickness
    for side, y, joint in (
        ("r", g.finger_offset_m, DOVETAIL_JOINTS[0]),
        ("l", -g.finger_offset_m, DOVETAIL_JOINTS[1]),
    ):
        mount = f"ssg_mount_{side}"
        parts.append(_link(mount, (0.004, 0.004, 0.004), (0.0, 0.0, 0.0), 0.01, "0.2 0.2 0.2 1"))
        parts.append(_joint(joint, "ssg_palm", mount, (-L / 2, y, h), "1 0 0", -2.1, 2.1, 1.5))
        parent = mount
        for k, (name, length) in enumerate(zip(flexion_joints(side, g), g.phalanx_lengths_m, strict=True)):
            link = f"ssg_phalanx_{side}{k + 1}"
            parts.append(_link(link, (length, w, w), (length / 2, 0.0, 0.0), 0.02, "0.95 0.95 0.95 1"))
            offset = 0.0 if k == 0 else g.phalanx_lengths_m[k - 1]
            parts.append(_joint(name, parent, link, (offset, 0.0, 0.0), "0 1 0", 0.0, g.max_flex_rad, 0.6))
            parent = link
    parts.append("</robot>")
    return "\n".join(parts)


def write_ssg_urdf(path: Path, geometry: SoftScoopGripperGeometry | None = None) -> Path:
    """Write the URDF (atomically) and return its path."""
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_suffix(".tmp")
    tmp.write_text(ssg_urdf(geometry), encoding="utf-8")
    tmp.replace(path)
    return path
