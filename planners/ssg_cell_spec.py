"""The Soft ScoopGripper bench of thesis ch. 3 as validated data: the arm with the SSG on its
flange, a table with a wall, an RGB-D camera overlooking the table and a drop-off box.

Frames: ``W`` is the world (table top z = 0, x away from the arm's base). ``F`` is the arm's
flange (z out of the flange). ``H`` is the hand, as in ``planners.scoop_grasp``: origin at the
centre of the flat scoop's top face, x from the palm toward the scoop tip, z the scoop's
normal toward the fingers. A bracket holds the palm's back on the flange (``SoftScoopGripperSpec
.T_flange_hand``). The TCP is H.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import Field, model_validator

from planners.cell_spec import (
    ArmSpec,
    BoxObstacleSpec,
    ContainerSpec,
    NonNegFloat,
    Pose,
    PositiveFloat,
    SafetyLimits,
    ServoSpec,
    SimSpec,
    StrictModel,
    Vec3,
)
from planners.scoop_grasp import SoftScoopGripperGeometry

PALM_DEPTH_M = 0.03  # the palm block's extent along H's x


class SoftScoopGripperSpec(StrictModel):
    """The SSG: two underactuated fingers (three rigid phalanges on compliant joints, one
    tendon motor flexing both along the synergy), each on a dovetail joint that turns its
    flexion plane, and a flat scoop on a hinge at the palm closed by a second tendon motor.
    Four Dynamixel motors: dovetail right, dovetail left, fingers, scoop."""

    model: Literal["ssg"] = "ssg"
    scoop_length_m: PositiveFloat = 0.101
    scoop_width_m: PositiveFloat = 0.070
    scoop_thickness_m: PositiveFloat = 0.004
    scoop_wedge_length_m: PositiveFloat = 0.02  # the tip is ground to a wedge this long
    scoop_tip_thickness_m: PositiveFloat = 0.0002
    scoop_max_close_rad: Annotated[float, Field(gt=0.0, lt=1.6)] = 0.9
    palm_height_m: PositiveFloat = 0.085  # the extended fingers' underside above the scoop
    finger_offset_m: PositiveFloat = 0.028
    finger_width_m: PositiveFloat = 0.016
    phalanx_lengths_m: tuple[PositiveFloat, PositiveFloat, PositiveFloat] = (0.045, 0.035, 0.030)
    max_flex_rad: Annotated[float, Field(gt=0.0, lt=2.0)] = math.radians(100.0)
    max_dovetail_rad: Annotated[float, Field(gt=0.0, le=math.pi)] = math.radians(120.0)
    flex_effort_per_joint_nm: PositiveFloat = 0.5  # each compliant joint's torque at full effort
    flex_speed_rad_s: PositiveFloat = 1.5  # the tendons reel in slowly (a winch on a horn)
    scoop_speed_rad_s: PositiveFloat = 0.6
    scoop_effort_nm: PositiveFloat = 1.0  # the scoop tendon's hinge torque at full effort
    servo: ServoSpec = ServoSpec(max_speed_rad_s=4.8, stall_torque_nm=4.1)  # XM430-W350 at 12 V
    mount_pitch_rad: Annotated[float, Field(ge=0.0, le=math.pi / 2)] = math.radians(45.0)
    mount_offset_m: Vec3 = (-0.05, 0.0, 0.02)  # the flange from the palm's back top edge, in H
    palm_mass_kg: PositiveFloat = 0.45
    scoop_friction: NonNegFloat = 0.2  # a smooth plate: food slides up its wedge
    finger_friction: NonNegFloat = 1.0

    def geometry(self) -> SoftScoopGripperGeometry:
        """The planner's view of the hand (the grasp model of ``planners.scoop_grasp``)."""
        return SoftScoopGripperGeometry(
            scoop_length_m=self.scoop_length_m,
            scoop_width_m=self.scoop_width_m,
            palm_height_m=self.finger_axis_height_m,
            finger_width_m=self.finger_width_m,
            finger_offset_m=self.finger_offset_m,
            phalanx_lengths_m=tuple(self.phalanx_lengths_m),
            max_flex_rad=self.max_flex_rad,
        )

    @property
    def finger_axis_height_m(self) -> float:
        """Height of the fingers' axes (their dovetail and flexion joints) above the scoop."""
        return self.palm_height_m + self.finger_width_m / 2

    @property
    def palm_block_height_m(self) -> float:
        """Height of the palm block above the scoop (fingers mount on its top)."""
        return self.palm_height_m + 0.03

    def T_flange_hand(self) -> np.ndarray:
        """H in F. A bracket holds the palm behind and above the flange's axis, pitched by
        ``mount_pitch_rad``: with the scoop flat, the flange's z axis points forward and down
        at that angle (the wrist stays above the table); at 0, H's x is F's z."""
        c, s = math.cos(self.mount_pitch_rad), math.sin(self.mount_pitch_rad)
        R_hand_flange = np.array([[s, 0.0, c], [0.0, -1.0, 0.0], [c, 0.0, -s]])  # columns: F's axes in H
        back = -self.scoop_length_m / 2 - PALM_DEPTH_M
        p_hand_flange = np.array([back, 0.0, self.palm_block_height_m]) + np.asarray(self.mount_offset_m)
        T_hand_flange = np.eye(4)
        T_hand_flange[:3, :3] = R_hand_flange
        T_hand_flange[:3, 3] = p_hand_flange
        return np.linalg.inv(T_hand_flange)

    def T_flange_tcp(self) -> np.ndarray:
        """The TCP (= H) in the flange frame."""
        return self.T_flange_hand()


class DepthCameraSpec(StrictModel):
    """A fixed RGB-D camera (RealSense-like) looking from ``eye_m`` at ``target_m`` (world);
    depth in metres with Gaussian noise of ``depth_noise_m`` (0: exact)."""

    eye_m: Vec3 = (0.55, -0.45, 0.65)
    target_m: Vec3 = (0.55, 0.0, 0.0)
    up: Vec3 = (0.0, 0.0, 1.0)
    width_px: Annotated[int, Field(ge=16, le=1920)] = 320
    height_px: Annotated[int, Field(ge=16, le=1080)] = 240
    hfov_rad: Annotated[float, Field(gt=0.1, lt=3.0)] = math.radians(69.0)
    near_m: PositiveFloat = 0.1
    far_m: PositiveFloat = 3.0
    depth_noise_m: NonNegFloat = 0.001


class SsgCellSpec(StrictModel):
    """The SSG bench: arm + SSG, table (z = 0), furniture (the wall), the drop-off box
    (a container), the RGB-D camera, limits and physics settings. ``object_area_xy_m`` is
    where trial objects are put on the table; ``wall`` names the furniture box the
    Experiment 2 objects lean on (its face toward −x is the wall surface)."""

    name: str
    arm: ArmSpec
    gripper: SoftScoopGripperSpec = SoftScoopGripperSpec()
    depth_camera: DepthCameraSpec = DepthCameraSpec()
    furniture: list[BoxObstacleSpec] = Field(default_factory=list)
    containers: list[ContainerSpec] = Field(default_factory=list)
    dropoff: str = "dropoff"
    wall: str = "wall"
    object_area_xy_m: tuple[float, float] = (0.55, 0.0)
    table_friction: NonNegFloat = 0.5
    surface_stiffness_n_m: PositiveFloat = 2000.0  # table and wall contacts
    surface_damping_n_s_m: PositiveFloat = 100.0
    safety: SafetyLimits
    sim: SimSpec = SimSpec()

    @model_validator(mode="after")
    def _cross_checks(self) -> SsgCellSpec:
        if self.dropoff not in {c.name for c in self.containers}:
            raise ValueError(f"dropoff {self.dropoff!r} is not one of the containers")
        if self.wall not in {f.name for f in self.furniture}:
            raise ValueError(f"wall {self.wall!r} is not one of the furniture boxes")
        if len(self.safety.joint_lower_rad) != len(self.arm.home_q_rad):
            raise ValueError("safety limits and arm.home_q_rad have different joint counts")
        return self

    def container(self, name: str) -> ContainerSpec:
        """The container called ``name``."""
        for c in self.containers:
            if c.name == name:
                return c
        raise KeyError(f"no container {name!r} in cell {self.name!r}")

    def furniture_box(self, name: str) -> BoxObstacleSpec:
        """The furniture box called ``name``."""
        for f in self.furniture:
            if f.name == name:
                return f
        raise KeyError(f"no furniture {name!r} in cell {self.name!r}")

    def wall_face_x_m(self) -> float:
        """World x of the wall's face toward the arm (the wall box must be axis-aligned)."""
        w = self.furniture_box(self.wall)
        return float(w.pose.xyz_m[0] - w.size_m[0] / 2)


__all__ = ["DepthCameraSpec", "Pose", "SoftScoopGripperSpec", "SsgCellSpec"]
