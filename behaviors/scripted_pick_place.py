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
from vision.food_detection import ContainerView, FoodDetection, detect_food
from vision.hsv import HsvRange
from vision.projection import pixel_to_plane

EventSink = Callable[[str, dict[str, Any]], None]


@dataclass(frozen=True)
class PickPlaceGeometry:
    """Where to pick and place, in the world frame (m): container floor centres and heights;
    the source's inner half sizes along its long and short sides, and its floor colour (0..1)."""

    source_xy_m: tuple[float, float]
    source_floor_z_m: float
    target_xy_m: tuple[float, float]
    target_floor_z_m: float
    T_tcp_camera: np.ndarray
    max_opening_m: float
    source_half_size_m: tuple[float, float]
    source_floor_rgb: tuple[float, float, float]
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


def _best_match(found: list[FoodDetection], item: ItemSpec) -> FoodDetection:
    """The detection whose size is nearest the item's footprint."""
    long_m, short_m = item.footprint_m
    return min(found, key=lambda d: abs(d.length_m - long_m) + abs(d.width_m - short_m))


def locate_item(
    camera: Camera,
    T_world_tcp: np.ndarray,
    geometry: PickPlaceGeometry,
    item: ItemSpec,
) -> tuple[np.ndarray, float | None]:
    """Scan the source container with the ch. 8.2.2 pipeline and pick the detection that best
    fits the item; return its centre on the floor (world, m) and the world yaw of its long
    axis (None when it is round). The tool must look straight down with its x axis along the
    container's long side."""
    g = geometry
    frame = camera.read()
    T_wc = T_world_tcp @ g.T_tcp_camera
    centre_w = np.array([*g.source_xy_m, g.source_floor_z_m])
    offset = (T_wc[:3, :3].T @ (T_wc[:3, 3] - centre_w))[:2]
    view = ContainerView(
        camera_height_m=float(T_wc[2, 3] - g.source_floor_z_m),
        half_size_m=g.source_half_size_m,
        camera_offset_m=(float(offset[0]), float(offset[1])),
    )
    K = frame.intrinsics.matrix()
    found = detect_food(frame.image_bgr, K, view, HsvRange.for_surface(g.source_floor_rgb))
    if not found:
        raise ItemNotFound("no item in the camera image of the source container")
    d = _best_match(found, item)
    centre = pixel_to_plane(d.centre_px, K, T_wc, g.source_floor_z_m + item.height_m / 2)
    long_axis_yaw = None
    if d.width_m > 0 and d.length_m / d.width_m > PickPlaceSettings().elongation_ratio:
        d_world = T_wc[:3, :3] @ np.array([math.cos(d.angle_rad), math.sin(d.angle_rad), 0.0])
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
        centre, long_yaw = locate_item(camera, arm.tcp_pose(), g, item)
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
