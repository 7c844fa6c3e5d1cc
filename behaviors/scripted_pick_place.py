"""A scripted pick-and-place skill for the Double-Scoop Gripper (the first job of the cell).

home → above the source container → scan with the palm camera → approach above the item →
guarded descent until the scoops touch the floor → close the scoops under the item → lift →
transfer above the target → lower → open → retreat. The skill takes only device interfaces
and the geometry it needs, so it runs the same against the sim, zenoh clients or fakes.
The tray-assembly state machines replace it; they reuse its moves.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from behaviors.top_down import T_world_tcp_down, nearest_equivalent_yaw, tool_yaw
from devices.interfaces import Arm, Camera, Gripper
from planners.cell_spec import ItemSpec
from vision.colour_blobs import HsvRange, detect_blobs, pixel_to_plane

EventSink = Callable[[str, dict[str, Any]], None]


@dataclass(frozen=True)
class PickPlaceGeometry:
    """Where to pick and place, in the world frame (m): container floor centres and heights."""

    source_xy_m: tuple[float, float]
    source_floor_z_m: float
    target_xy_m: tuple[float, float]
    target_floor_z_m: float
    T_tcp_camera: np.ndarray
    max_opening_m: float
    source_long_axis_yaw_rad: float = 0.0


@dataclass(frozen=True)
class PickPlaceSettings:
    """Heights (m above the floor), speeds and forces of the scripted skill."""

    scan_height_m: float = 0.17
    approach_height_m: float = 0.06
    lift_height_m: float = 0.16
    release_height_m: float = 0.012
    floor_clearance_m: float = 0.0005
    descent_speed_m_s: float = 0.08
    contact_force_n: float = 8.0
    opening_margin_m: float = 0.035
    elongation_ratio: float = 1.6


@dataclass
class PickPlaceOutcome:
    """What the skill did: the phases it went through, whether it ran to the end, and why it
    stopped early if it did. Whether the item really moved is for the world to tell."""

    completed: bool = False
    failure: str | None = None
    item_xy_m: tuple[float, float] | None = None
    phases: list[str] = field(default_factory=list)


class ItemNotFound(RuntimeError):
    """The camera saw no item of the requested colour."""


def locate_item(
    camera: Camera, T_world_tcp: np.ndarray, T_tcp_camera: np.ndarray, item: ItemSpec, floor_z_m: float
) -> tuple[np.ndarray, float | None]:
    """Find the largest blob of the item's colour; return its centre on the floor (world, m) and
    the world yaw of its long axis (None when the blob is round)."""
    frame = camera.read()
    blobs = detect_blobs(frame.image_bgr, HsvRange.around_rgb(item.colour_rgb))
    if not blobs:
        raise ItemNotFound("no item of the requested colour in the camera image")
    b = blobs[0]
    T_wc = T_world_tcp @ T_tcp_camera
    K = frame.intrinsics.matrix()
    centre = pixel_to_plane(b.centre_px, K, T_wc, floor_z_m + item.height_m / 2)
    long_axis_yaw = None
    if b.width_px > 0 and b.length_px / b.width_px > PickPlaceSettings().elongation_ratio:
        d_img = np.array([math.cos(b.angle_rad), math.sin(b.angle_rad), 0.0])
        d_world = T_wc[:3, :3] @ d_img
        long_axis_yaw = math.atan2(d_world[1], d_world[0])
    return centre, long_axis_yaw


def scripted_pick_place(
    arm: Arm,
    gripper: Gripper,
    camera: Camera,
    home_q_rad: np.ndarray,
    item: ItemSpec,
    geometry: PickPlaceGeometry,
    settings: PickPlaceSettings | None = None,
    on_event: EventSink | None = None,
) -> PickPlaceOutcome:
    """Run the scripted pick-and-place once; never raises for a failed grasp, only reports it."""
    s = settings or PickPlaceSettings()
    out = PickPlaceOutcome()
    emit = on_event or (lambda name, data: None)

    def phase(name: str, **data: Any) -> None:
        out.phases.append(name)
        emit(name, data)

    g = geometry
    phase("home")
    arm.move_joints(home_q_rad)
    # Close the scoops along the container's long side: the open fingers need the room.
    yaw0 = nearest_equivalent_yaw(g.source_long_axis_yaw_rad, tool_yaw(arm.tcp_pose()))
    above = T_world_tcp_down((*g.source_xy_m, g.source_floor_z_m + s.scan_height_m), yaw0)
    phase("above_source", xyz_m=above[:3, 3].tolist())
    arm.move_to_pose(above)
    gripper.open(g.max_opening_m)
    try:
        centre, long_yaw = locate_item(camera, arm.tcp_pose(), g.T_tcp_camera, item, g.source_floor_z_m)
    except ItemNotFound as e:
        out.failure = str(e)
        phase("scan_failed", reason=str(e))
        arm.move_joints(home_q_rad)
        return out
    out.item_xy_m = (float(centre[0]), float(centre[1]))
    # The scoops close along tool x: put an elongated item's long axis along tool y.
    yaw = yaw0 if long_yaw is None else nearest_equivalent_yaw(long_yaw + math.pi / 2, yaw0)
    phase("scanned", item_xy_m=list(out.item_xy_m), long_axis_yaw_rad=long_yaw, tool_yaw_rad=yaw)
    across = item.footprint_m[1] if long_yaw is not None else item.footprint_m[0]
    arm.move_linear(T_world_tcp_down((centre[0], centre[1], g.source_floor_z_m + s.approach_height_m), yaw))
    gripper.open(min(across + s.opening_margin_m, g.max_opening_m))
    phase("descend")
    r = arm.guarded_move_linear(
        T_world_tcp_down((centre[0], centre[1], g.source_floor_z_m + s.floor_clearance_m), yaw),
        s.contact_force_n,
        s.descent_speed_m_s,
    )
    phase("touched", status=r.status, force_n=r.wrench.force_n.tolist() if r.wrench else None)
    gs = gripper.close(1.0)
    phase("closed", opening_m=gs.opening_m, motor_load=list(gs.motor_load))
    arm.move_linear(T_world_tcp_down((centre[0], centre[1], g.source_floor_z_m + s.lift_height_m), yaw))
    phase("lifted")
    over = T_world_tcp_down((*g.target_xy_m, g.target_floor_z_m + s.lift_height_m), yaw)
    arm.move_to_pose(over)
    phase("over_target", xyz_m=over[:3, 3].tolist())
    arm.move_linear(T_world_tcp_down((*g.target_xy_m, g.target_floor_z_m + s.release_height_m), yaw), 0.15)
    gripper.open(g.max_opening_m)
    phase("released")
    arm.move_linear(over)
    phase("retreated")
    out.completed = True
    return out
