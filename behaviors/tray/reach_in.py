"""Picks from a container under a shelf board (thesis Fig. 8.1's middle pan): the DSG on its
pipe tilted in from the container's open side, the way the thesis reached where "it is not
possible to perform top grasps" (ch. 8.2).

The tool's x axis points in (``SourceContainer.reach_in_xy``) and the tool is tilted about its
y axis so that its bottom swings in and the pipe leans out of the open side, over the robot's
side of the board. Opened by the tilt, the outer scoop lies flat on the floor with its wedge
pointing in; the inner one stands high. Every pick strategy of ch. 8.2.3 runs as one motion
there: the flat scoop comes down behind what it takes and slides in along the floor under
force control (pressing the floor, so the wedge stays under the food) until the food, driven
against the far wall or the food beyond it, stops it; then both scoops close over it. The
board keeps the arm from turning the tool level inside: it lifts tilted, backs out past the
board and levels there.

In the simulated roofed cell (``config/cells/dsg_ur5_roofed.yaml``) this does not pick yet: the
slide pushes rolling food ahead of the wedge, and the far wall that would stop it lies beyond
the reach the wrist leaves under the board (README, "The roofed pan").

Frames: world (m, rad); tool x is the closing direction, z points along the pipe to the scoops.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from scoopcell.behaviors.top_down import T_world_tcp_down
from scoopcell.behaviors.tray.pick_skills import GraspPlan, PickSettings, level_tool, reach, slide_on_floor
from scoopcell.behaviors.tray.scan import Sighting, SourceContainer
from scoopcell.behaviors.tray.strategy_choice import PickStrategy
from scoopcell.devices.errors import MotionRejected
from scoopcell.devices.interfaces import Arm, Gripper, MoveResult
from scoopcell.planners.grippers.dsg import DoubleScoopGripperSpec


def _in_dir(source: SourceContainer) -> np.ndarray:
    v = np.array([*source.reach_in_xy, 0.0])
    return v / np.linalg.norm(v)


def _half_sizes_m(source: SourceContainer) -> tuple[float, float]:
    """The container's inner half sizes along the way in and across it (m)."""
    long_dir = source.to_world_dir(np.array([1.0, 0.0]))
    in_along_long = abs(float(long_dir @ _in_dir(source))) > 0.5
    hl, hs = source.half_size_m
    return (hl, hs) if in_along_long else (hs, hl)


def _half_depth_m(source: SourceContainer) -> float:
    return _half_sizes_m(source)[0]


def T_world_tcp_reach_in(
    xyz_m: np.ndarray | Sequence[float], source: SourceContainer, tilt_rad: float
) -> np.ndarray:
    """The TCP pose at ``xyz_m`` (world, m) with the tool x along the way into ``source`` and
    the tool tilted in by ``tilt_rad`` about its y axis (its +x side raised)."""
    d = _in_dir(source)
    T = T_world_tcp_down(np.asarray(xyz_m, dtype=float), math.atan2(d[1], d[0]))
    c, s = math.cos(tilt_rad), math.sin(tilt_rad)
    T[:3, :3] = T[:3, :3] @ np.array([[c, 0.0, s], [0.0, 1.0, 0.0], [-s, 0.0, c]])
    return T


def reach_in_scan_pose(source: SourceContainer, settings: PickSettings) -> np.ndarray:
    """Where the palm camera looks into a roofed container: the TCP ``reach_in_scan_inset_m``
    in from the open side's wall, ``reach_in_scan_height_m`` above the floor, tilted in by
    ``reach_in_scan_tilt_rad`` (its view then spans the floor from the near wall to the far
    one) with the camera's wide side across the container."""
    d = _in_dir(source)
    wall = np.array([*source.centre_xy_m, source.floor_z_m]) - d * _half_depth_m(source)
    p = wall + d * settings.reach_in_scan_inset_m
    p[2] = source.floor_z_m + settings.reach_in_scan_height_m
    # The camera's wide side (its image x, the tool's x) across the container: the tool turned
    # a quarter and tilted in about its own x axis.
    T = T_world_tcp_down(p, math.atan2(d[1], d[0]) + math.pi / 2)
    c, s_ = math.cos(settings.reach_in_scan_tilt_rad), math.sin(settings.reach_in_scan_tilt_rad)
    for sign in (1.0, -1.0):
        R_x = np.array([[1.0, 0.0, 0.0], [0.0, c, -sign * s_], [0.0, sign * s_, c]])
        R = T[:3, :3] @ R_x
        if float(R[:, 2] @ d) > 0.0:  # the tool's bottom (the camera's view) points in
            break
    T[:3, :3] = R
    return T


def reach_in_staging_pose(source: SourceContainer, settings: PickSettings) -> np.ndarray:
    """The scan pose backed out of the open side by ``reach_in_staging_m``: where a joint
    move may take the tool before the straight line in (a joint move's sweep would catch the
    shelf's sides)."""
    T = reach_in_scan_pose(source, settings)
    T[:3, 3] -= _in_dir(source) * settings.reach_in_staging_m
    return T


def plan_reach_in(
    strategy: PickStrategy,
    chosen: Sequence[Sighting],
    gripper: DoubleScoopGripperSpec,
    settings: PickSettings,
    source: SourceContainer,
) -> GraspPlan:
    """The reach-in grasp for what a strategy chose: the flat scoop opened by the tilt, its
    wedge behind the nearest of the chosen items, centred across on the group but with the
    scoops' width clear of the side walls (m, world)."""
    d = _in_dir(source)[:2]
    across = np.array([-d[1], d[0]])
    centres = np.array([np.asarray(s.centre_m[:2], dtype=float) for s in chosen])
    c0 = np.asarray(source.centre_xy_m, dtype=float)
    depth = centres @ d
    near = int(np.argmin(depth))
    half_in = max(_extent_along(s, d) for s in chosen) / 2
    # Across: the group's middle, moved in so the scoops' width stays off the side walls.
    half_across_room = _half_sizes_m(source)[1] - gripper.scoop_width_m / 2 - 0.005
    a = float(np.clip((centres @ across).mean() - c0 @ across, -half_across_room, half_across_room))
    centre = c0 + across * a + d * (float(depth[near]) - c0 @ d)
    phi = settings.reach_in_tilt_rad
    return GraspPlan(
        strategy,
        (float(centre[0]), float(centre[1])),
        math.atan2(d[1], d[0]),
        2.0 * gripper.tip_half_opening_m(min(phi, gripper.max_open_rad)),
        wall_normal_in=(float(-d[0]), float(-d[1]), 0.0),
        tilt_rad=phi,
        item_half_across_m=half_in,
        reach_in=True,
        # The flange (the tool's length back along the pipe) and the wrist beyond it stay
        # before the board's front edge.
        reach_in_depth_m=source.roof_edge_in_m
        + gripper.tcp_offset_m * math.sin(phi)
        - settings.reach_in_wrist_room_m,
    )


def _extent_along(s: Sighting, d: np.ndarray) -> float:
    if s.long_axis_yaw_rad is None:
        return s.length_m
    a = abs(math.cos(s.long_axis_yaw_rad) * d[0] + math.sin(s.long_axis_yaw_rad) * d[1])
    return a * s.length_m + math.sqrt(max(1.0 - a * a, 0.0)) * s.width_m


def reach_in_grasp(
    arm: Arm, gripper: Gripper, plan: GraspPlan, source: SourceContainer, s: PickSettings
) -> MoveResult:
    """Execute a reach-in ``plan`` from the scan pose: open by the tilt, move (tilted) over the
    start, zero the wrist in free air, set the flat scoop on the floor behind the item, slide
    it in along the floor under force control until the food stops it, close."""
    d = _in_dir(source)
    z0 = source.floor_z_m
    phi = plan.tilt_rad
    c = np.array([*plan.centre_xy_m, z0])
    front = np.array([*source.centre_xy_m, z0]) - d * _half_depth_m(source)
    back_m = 2.0 * _half_depth_m(source)
    # The flat tip behind the item by the standoff, but inside the open side's wall.
    behind = max(float((c - front) @ d) - plan.item_half_across_m - s.wall_standoff_m, 0.004)
    far_tip = c - d * (float((c - front) @ d) - behind)
    half_open = plan.opening_m / 2
    tcp = far_tip + d * half_open * math.cos(phi)
    tcp_z = z0 + half_open * math.sin(phi)
    centre = np.array([*source.centre_xy_m, z0])
    if float((tcp - centre) @ d) > plan.reach_in_depth_m:
        raise MotionRejected(
            f"{source.name}: the item lies too deep under the board for the wrist "
            f"(the TCP would go {float((tcp - centre) @ d):.3f} m in, {plan.reach_in_depth_m:.3f} m at most)"
        )
    above = T_world_tcp_reach_in((tcp[0], tcp[1], tcp_z + s.reach_in_approach_m), source, phi)
    # Out of the scan pose to the staging point, turned there to the grasp's tilt (clear of
    # the board), opened, in at the scan's height (the flat scoop's heel clears the open
    # side's wall), then down.
    height = arm.tcp_pose()[2, 3]
    staging = reach_in_staging_pose(source, s)[:3, 3]
    reach(arm, T_world_tcp_reach_in((staging[0], staging[1], height), source, phi))
    gripper.open(plan.opening_m)
    reach(arm, T_world_tcp_reach_in((tcp[0], tcp[1], height), source, phi))
    reach(arm, above)
    slide_m = min(back_m - behind + 0.01, plan.reach_in_depth_m - float((tcp - centre) @ d))
    return slide_on_floor(arm, gripper, above, tcp_z, d, slide_m, s)


def lift_along_pipe(arm: Arm, distance_m: float) -> MoveResult:
    """Draw the tool back along its pipe by ``distance_m``: out of the open side and up at
    once, the way that keeps the tilted tool clear of the board over it."""
    T = arm.tcp_pose()
    T[:3, 3] -= T[:3, 2] * distance_m
    return reach(arm, T)


def level_tool_needed(arm: Arm) -> bool:
    """Whether the tool is tilted (its z axis more than 0.1° off straight down)."""
    return float(-arm.tcp_pose()[2, 2]) < math.cos(math.radians(0.1))


def back_out_and_level(
    arm: Arm, source: SourceContainer, step_m: float = 0.02, most_m: float = 0.4
) -> MoveResult | None:
    """From a lifted reach-in grasp: draw the tool back, tilted as it is, ``step_m`` at a
    time (along its pipe until its scoops clear the open side's wall, then straight out), to
    the first place where it turns level clear of the board, and turn it level there (None:
    it is level already). Raises
    MotionRejected (the last refusal) when no such place lies within ``most_m``."""
    if not level_tool_needed(arm):
        return None
    d = _in_dir(source)
    back = -arm.tcp_pose()[:3, 2]
    clear_z = source.floor_z_m + source.wall_height_m + 0.10  # the closed scoops turn level clear of it
    last: MotionRejected | None = None
    for _ in range(max(round(most_m / step_m), 1)):
        T = arm.tcp_pose()
        # Along the pipe until the scoops clear the open side's wall, then straight out.
        T[:3, 3] += (back if T[2, 3] < clear_z else -d) * step_m
        try:
            arm.move_linear(T)
        except MotionRejected as e:
            last = e
            break
        try:
            levelled = level_tool(arm)
        except MotionRejected as e:
            last = e
            continue
        if levelled is not None:
            return levelled
    raise last or MotionRejected(
        f"no place within {most_m:.2f} m out of {source.name} to turn the tool level"
    )
