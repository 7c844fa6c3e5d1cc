"""The three place strategies of thesis ch. 8.2.3 (Fig. 8.5) as narrow skills over the Arm and
Gripper interfaces. Each starts with the closed scoops holding the food above the container at
the transfer height and ends with the scoops open and retreated above it.

- ``floor`` (plate): down to just above the floor, open, the scoop tips running on the floor;
- ``both_walls`` (bowl): down until the closed plate rests on the bowl's flared wall, open: the
  two scoops slide down the wall and the food drops between them;
- ``over_rim`` (glass): level, the closed plate's seam over the glass's axis just above its
  rim, open gently: the food slides to the seam and drops through it. (The thesis lays one
  scoop on the glass's wall; a trough tilted along the scoops with its low end over the glass
  placed 92 of the 100 items of the competition's glass trials, this 99.)

Frames: world (m, rad); the tool's x axis is the closing direction, z points down.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from scoopcell.behaviors.top_down import T_world_tcp_down, tool_yaw
from scoopcell.behaviors.tray.strategy_choice import PlaceStrategy
from scoopcell.devices.interfaces import Arm, Gripper
from scoopcell.planners.grippers.dsg import DoubleScoopGripperSpec
from scoopcell.planners.specs import ContainerSpec

_DOWN = np.array([0.0, 0.0, -1.0])


@dataclass(frozen=True)
class PlaceSettings:
    """Heights above the container floor (m), speeds (m/s), forces (N) and angles (rad)."""

    transfer_height_m: float = 0.16
    release_height_m: float = 0.012
    lower_speed_m_s: float = 0.15
    rest_force_n: float = 3.0
    glass_clearance_m: float = 0.015
    open_opening_m: float = 0.14
    bowl_open_steps: int = 12  # the scoops open in this many waited steps (food slides, not flung)
    glass_open_steps: int = 20  # more for the glass: the food must drop through its narrow mouth


@dataclass(frozen=True)
class TargetContainer:
    """A release container in the world (m): floor centre, floor and rim diameters (a plate's
    flat floor and rim, a bowl's flare, a glass), wall height."""

    name: str
    kind: str
    floor_xyz_m: tuple[float, float, float]
    floor_diameter_m: float
    top_diameter_m: float
    wall_height_m: float

    @classmethod
    def from_spec(cls, c: ContainerSpec) -> TargetContainer:
        """From a container of the cell config (a box counts by its smaller side)."""
        if c.kind == "box":
            d = min(c.inner_size_m or (0.0, 0.0))
            return cls(
                c.name, c.kind, (c.pose.xyz_m[0], c.pose.xyz_m[1], c.pose.xyz_m[2]), d, d, c.wall_height_m
            )
        d0 = float(c.inner_diameter_m or 0.0)
        return cls(
            c.name,
            c.kind,
            (c.pose.xyz_m[0], c.pose.xyz_m[1], c.pose.xyz_m[2]),
            d0,
            float(c.top_diameter_m or d0),
            c.wall_height_m,
        )

    def diameter_at_m(self, height_m: float) -> float:
        """Inner diameter at ``height_m`` above the floor (linear flare)."""
        f = min(max(height_m / self.wall_height_m, 0.0), 1.0)
        return self.floor_diameter_m + (self.top_diameter_m - self.floor_diameter_m) * f


def _over_rim(arm: Arm, gripper: Gripper, container: TargetContainer, yaw: float, s: PlaceSettings) -> None:
    """Release into a glass narrower than a scoop: level, the closed plate's seam over the
    glass's axis and just above its rim (not on it: resting there, the opening scoops drag on
    the rim and the food spills outside), open gently: the plates tilt into a V and the food
    slides to the seam and drops through it into the glass."""
    x, y, z0 = container.floor_xyz_m
    arm.move_linear(
        T_world_tcp_down((x, y, z0 + container.wall_height_m + s.glass_clearance_m), yaw), s.lower_speed_m_s
    )
    _open_gently(gripper, s, s.glass_open_steps)


def _open_gently(gripper: Gripper, s: PlaceSettings, steps: int) -> None:
    """Open in steps, each waited for: the scoops tilt inward a little at a time and the food
    slides to the tips and drops between them instead of being flung off a fast-opening scoop."""
    start = gripper.state().opening_m
    for k in range(1, steps + 1):
        gripper.open(start + (s.open_opening_m - start) * k / steps)


def over_container(container: TargetContainer, yaw_rad: float, settings: PlaceSettings) -> np.ndarray:
    """The transfer pose above a container: level, at the transfer height above its floor."""
    x, y, z = container.floor_xyz_m
    return T_world_tcp_down((x, y, z + settings.transfer_height_m), yaw_rad)


def place(
    arm: Arm,
    gripper: Gripper,
    strategy: PlaceStrategy,
    container: TargetContainer,
    gripper_spec: DoubleScoopGripperSpec,
    settings: PlaceSettings,
) -> None:
    """Release what the scoops hold into ``container`` with ``strategy``, from above it."""
    s = settings
    here = arm.tcp_pose()
    yaw = tool_yaw(here)
    x, y, z0 = container.floor_xyz_m
    over = over_container(container, yaw, s)
    if strategy == "floor":
        arm.move_linear(T_world_tcp_down((x, y, z0 + s.release_height_m), yaw), s.lower_speed_m_s)
        gripper.open(s.open_opening_m)
    elif strategy == "both_walls":
        # The height at which the closed plate's length spans the flare, and a little below it:
        # a contact move (force-guarded, compliant downward) until the plate rests on the wall.
        plate_long = 2.0 * (gripper_spec.scoop_depth_m + 0.001)
        d0, d1, h = container.floor_diameter_m, container.top_diameter_m, container.wall_height_m
        rest_h = h * (plate_long - d0) / (d1 - d0) if d1 > d0 else h
        rest_h = min(max(rest_h, s.release_height_m), h)
        arm.guarded_move_linear(over, s.rest_force_n, 0.05)  # zero the wrist sensor in free air
        arm.force_move_linear(
            T_world_tcp_down((x, y, z0 + rest_h - 0.01), yaw), _DOWN, 0.5, 0.08, stop_force_n=s.rest_force_n
        )
        _open_gently(gripper, s, s.bowl_open_steps)
    else:
        _over_rim(arm, gripper, container, yaw, s)
    arm.move_linear(over)
    gripper.close()  # narrow again before the arm moves on
