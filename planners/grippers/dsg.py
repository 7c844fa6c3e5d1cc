"""The Double-Scoop Gripper (thesis ch. 8) as data and geometry: its spec, and the fingers'
outline (the scoops and their yokes) at an opening, in the TCP frame (m).
"""

from __future__ import annotations

import itertools
import math
from dataclasses import dataclass
from typing import Annotated, Literal

import coal
import numpy as np
from pydantic import Field

from scoopcell.planners.collision import ToolPart
from scoopcell.planners.specs import NonNegFloat, PositiveFloat, ServoSpec, StrictModel


class DoubleScoopGripperSpec(StrictModel):
    """The Double-Scoop Gripper (thesis ch. 8): two tendon-driven fingers ending in scoops.

    Frames: the gripper frame ``G`` is the arm's flange frame (z out of the flange, along the
    pipe). The tool frame ``TCP`` lies at the centre of the underside of the closed scoop plate,
    with the same orientation as ``G``.
    """

    model: Literal["dsg"] = "dsg"
    pipe_length_m: PositiveFloat = 0.20
    pipe_radius_m: PositiveFloat = 0.016
    palm_thickness_m: PositiveFloat = 0.015
    scoop_width_m: PositiveFloat = 0.10
    scoop_depth_m: PositiveFloat = 0.06
    scoop_thickness_m: PositiveFloat = 0.003
    scoop_wedge_length_m: PositiveFloat = 0.015
    scoop_tip_thickness_m: PositiveFloat = 0.0004
    wall_height_m: PositiveFloat = 0.025
    wall_thickness_m: PositiveFloat = 0.002
    finger_drop_m: PositiveFloat = 0.07
    flat_sweep_rad: Annotated[float, Field(gt=0.0, lt=1.2)] = math.radians(35.0)
    max_open_rad: Annotated[float, Field(gt=0.0, lt=1.6)] = math.radians(60.0)
    hinge_stiffness_nm_per_rad: PositiveFloat = 1.2
    hinge_preload_nm: NonNegFloat = 0.05
    hinge_max_deflection_rad: PositiveFloat = 0.6
    tendon_ratio: PositiveFloat = 1.0
    # the highest closing effort (fraction of the servos' stall torque) the gripper's own node
    # accepts, whoever asks: lower it for a cell of fragile food
    max_close_effort: Annotated[float, Field(gt=0.0, le=1.0)] = 1.0
    servo: ServoSpec = ServoSpec()
    mass_kg: PositiveFloat = 0.45
    payload_kg: PositiveFloat = 0.65

    @property
    def tcp_offset_m(self) -> float:
        """Distance along the flange z axis from the flange to the TCP (closed plate underside)."""
        return self.pipe_length_m + self.palm_thickness_m + self.finger_drop_m

    def T_flange_tcp(self) -> np.ndarray:
        """The 4x4 pose of the TCP in the flange frame: a pure offset along z."""
        T = np.eye(4)
        T[2, 3] = self.tcp_offset_m
        return T

    @property
    def camera_offset_m(self) -> float:
        """Distance along the flange z axis from the flange to the palm camera's optical centre."""
        return self.pipe_length_m + self.palm_thickness_m + 0.001

    def T_tcp_camera(self) -> np.ndarray:
        """The palm camera (OpenCV axes, aligned with the tool frame) in the TCP frame."""
        T = np.eye(4)
        T[2, 3] = self.camera_offset_m - self.tcp_offset_m
        return T

    @property
    def scoop_inner_width_m(self) -> float:
        """The room between a scoop's two side walls (m), across the closing direction."""
        return self.scoop_width_m - 2.0 * self.wall_thickness_m

    @property
    def squeeze_lever_m(self) -> float:
        """Distance from a finger's pivot to where food resting on a scoop presses on it (m):
        the finger's drop plus half the scoop's depth."""
        return self.finger_drop_m + self.scoop_depth_m / 2

    def pinch_lever_m(self, contact_height_m: float) -> float:
        """Moment arm about a finger's pivot (m) of a force along the closing axis that an
        item standing on the floor puts on a scoop at ``contact_height_m`` above the plates'
        closed level (where the open, near-upright plates meet its side): the pivot's height
        above that contact, and never below a third of the finger's drop. A brick's top edge
        pinched 24 mm up presses the scoops on a 46 mm arm, not on the 100 mm of a load
        resting on them: the same torque squeezes it twice as hard."""
        return max(self.finger_drop_m - contact_height_m, self.finger_drop_m / 3)

    def close_effort_for_squeeze(self, force_n: float, contact_height_m: float = 0.0) -> float:
        """The closing effort (fraction of the servos' stall torque) at which the scoops press
        an item between them with at most ``force_n`` (N): each finger's torque over the
        shorter of the two levers, resting and pinched at ``contact_height_m`` (m)."""
        lever_m = min(self.squeeze_lever_m, self.pinch_lever_m(contact_height_m))
        torque_nm = force_n * lever_m
        return torque_nm * self.tendon_ratio / self.servo.stall_torque_nm

    def tip_half_opening_m(self, open_rad: float) -> float:
        """Distance of each scoop tip from the gripper axis with the fingers opened by ``open_rad``."""
        w = self.pivot_offset_m
        gap = 0.001
        return w + (gap - w) * math.cos(open_rad) + self.finger_drop_m * math.sin(open_rad)

    def open_angle_for_width(self, width_m: float) -> float:
        """Finger angle in radians that puts the two scoop tips ``width_m`` apart (clipped to range)."""
        lo, hi = 0.0, self.max_open_rad
        target = width_m / 2.0
        if target <= self.tip_half_opening_m(lo):
            return lo
        if target >= self.tip_half_opening_m(hi):
            return hi
        for _ in range(40):
            mid = 0.5 * (lo + hi)
            if self.tip_half_opening_m(mid) < target:
                lo = mid
            else:
                hi = mid
        return 0.5 * (lo + hi)

    @property
    def pivot_offset_m(self) -> float:
        """Horizontal offset of each finger pivot from the gripper axis.

        Chosen so that the scoop tip is at the same depth closed and opened by ``flat_sweep_rad``:
        the tip then runs along the floor during a close from up to that opening.
        """
        return self.finger_drop_m * math.tan(self.flat_sweep_rad / 2.0)


def finger_profile_m(g: DoubleScoopGripperSpec, open_rad: float) -> np.ndarray:
    """One finger's outline in its plane, opened by ``open_rad``: the pivot, the scoop tip, the
    plate's outer bottom edge and the top of its outer wall, as (x outward from the tool axis,
    height above the closed plate's underside = the TCP) rows (m). Both fingers are mirror
    images across the tool's y–z plane; across y each spans the scoop width."""
    p, d = g.pivot_offset_m, g.finger_drop_m
    outer = g.scoop_depth_m + 0.001 - p
    # Relative to the pivot, closed: x outward, z down from the palm.
    pts = np.array([[0.0, 0.0], [0.001 - p, d], [outer, d], [outer, d - g.wall_height_m]])
    c, s = np.cos(open_rad), np.sin(open_rad)
    x = p + pts[:, 0] * c + pts[:, 1] * s
    z_down = -pts[:, 0] * s + pts[:, 1] * c
    return np.column_stack([x, d - z_down])


def finger_reach_m(g: DoubleScoopGripperSpec, open_rad: float, below_height_m: float) -> float:
    """How far out from the tool axis (m) the fingers opened by ``open_rad`` reach at heights
    up to ``below_height_m`` above the scoop tips (what a container wall of that height must
    clear, the tips resting on its floor). Parts higher up pass over the wall."""
    prof = finger_profile_m(g, open_rad)
    prof[:, 1] -= prof[1, 1]  # heights above the tip
    poly = np.vstack([prof, prof[:1]])
    reach = max((x for x, z in prof if z <= below_height_m), default=0.0)
    for (x0, z0), (x1, z1) in itertools.pairwise(poly):
        if (z0 - below_height_m) * (z1 - below_height_m) < 0:
            reach = max(reach, x0 + (x1 - x0) * (below_height_m - z0) / (z1 - z0))
    return float(reach)


def finger_half_width_m(g: DoubleScoopGripperSpec) -> float:
    """Half the fingers' extent across the closing direction (m): the scoop width and the
    yokes' side bars beside it (4 mm bars 2 mm out, ``sim_cell.grippers.dsg_model``)."""
    return g.scoop_width_m / 2 + 0.006


SCOOP_FLOOR_CLEARANCE_M = 0.004  # the finger envelope starts this far above the scoop tips


@dataclass(frozen=True)
class DsgToolGeometry:
    """The Double-Scoop Gripper's collision shapes on the flange (a ``ToolGeometry``): the
    pipe, the palm and the fingers' envelope, whose shape follows the opening."""

    g: DoubleScoopGripperSpec
    prefix: str = "dsg_"

    def _T_flange_tcp(self) -> np.ndarray:
        T = np.eye(4)
        T[2, 3] = self.g.pipe_length_m + self.g.palm_thickness_m + self.g.finger_drop_m
        return T

    def parts(self) -> list[ToolPart]:
        """Pipe, palm and the closed fingers' envelope, flange frame (z along the pipe)."""
        g = self.g
        T_pipe, T_palm = np.eye(4), np.eye(4)
        T_pipe[2, 3] = g.pipe_length_m / 2
        T_palm[2, 3] = g.pipe_length_m + g.palm_thickness_m / 2
        palm = coal.Box(2 * g.pivot_offset_m + 0.03, g.scoop_width_m + 0.02, g.palm_thickness_m)
        return [
            ToolPart("dsg_pipe", coal.Cylinder(g.pipe_radius_m, g.pipe_length_m), T_pipe),
            ToolPart("dsg_palm", palm, T_palm),
            ToolPart("dsg_fingers", finger_envelope(g, 0.0), self._T_flange_tcp()),
        ]

    def resized_part(self, open_rad: float) -> tuple[str, coal.CollisionGeometry] | None:
        """The fingers' envelope at ``open_rad``."""
        return "dsg_fingers", finger_envelope(self.g, max(open_rad, 0.0))


def finger_envelope(g: DoubleScoopGripperSpec, open_rad: float) -> coal.Convex:
    """The convex hull of both fingers opened by ``open_rad`` (their outlines from
    ``finger_profile_m`` across the scoop width), in the TCP frame (z toward the palm is
    −z). Nothing of it lies lower than ``SCOOP_FLOOR_CLEARANCE_M`` above the tips, so
    scoops resting on a container floor do not count as a collision."""
    prof = finger_profile_m(g, open_rad)
    floor = prof[1, 1] + SCOOP_FLOOR_CLEARANCE_M
    half_y = finger_half_width_m(g)
    pts = [(side * x, y, -max(h, floor)) for side in (-1.0, 1.0) for x, h in prof for y in (-half_y, half_y)]
    vertices = coal.StdVec_Vec3s()
    for v in pts:
        vertices.append(np.asarray(v, dtype=float))
    hull = coal.Convex.convexHull(vertices, False, "Qt")
    hull.computeLocalAABB()
    return hull
