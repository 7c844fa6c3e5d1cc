"""Validated, immutable data shared by every cell: the strict base model, poses, arms, servos,
cameras, furniture boxes, containers, safety limits and the simulation's settings. Units are
in the field names (``_m``, ``_rad``, ``_kg``, ``_n``, ``_s``); poses are in the world frame ``W``
(table top at z = 0) unless a field says otherwise.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

import numpy as np
from pydantic import BaseModel, ConfigDict, Field, model_validator
from scipy.spatial.transform import Rotation

PositiveFloat = Annotated[float, Field(gt=0.0)]


NonNegFloat = Annotated[float, Field(ge=0.0)]


Vec3 = tuple[float, float, float]


class StrictModel(BaseModel):
    """Base of every config model: unknown keys are refused and instances are immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True)


class Pose(StrictModel):
    """A rigid pose: translation in metres and roll-pitch-yaw (extrinsic xyz) in radians."""

    xyz_m: Vec3 = (0.0, 0.0, 0.0)
    rpy_rad: Vec3 = (0.0, 0.0, 0.0)

    def matrix(self) -> np.ndarray:
        """The 4x4 homogeneous transform of this pose."""
        T = np.eye(4)
        T[:3, :3] = Rotation.from_euler("xyz", self.rpy_rad).as_matrix()
        T[:3, 3] = self.xyz_m
        return T

    def quaternion_xyzw(self) -> tuple[float, float, float, float]:
        """The orientation as a quaternion (x, y, z, w), the order pybullet uses."""
        q = Rotation.from_euler("xyz", self.rpy_rad).as_quat()
        return (float(q[0]), float(q[1]), float(q[2]), float(q[3]))


class ArmSpec(StrictModel):
    """Which arm model the cell has, where its base stands and its home configuration."""

    model: Literal["ur5", "iiwa7"]
    base_pose: Pose = Pose()
    home_q_rad: list[float]

    @model_validator(mode="after")
    def _home_matches_dof(self) -> ArmSpec:
        dof = 6 if self.model == "ur5" else 7
        if len(self.home_q_rad) != dof:
            raise ValueError(
                f"home_q_rad has {len(self.home_q_rad)} values, the {self.model} has {dof} joints"
            )
        return self


class ServoSpec(StrictModel):
    """A Dynamixel-MX-28-like position servo as seen at its horn.

    Defaults are the MX-28AT datasheet at 12 V: 55 rev/min no-load speed, 2.5 N·m stall torque.
    """

    max_speed_rad_s: PositiveFloat = 5.76
    stall_torque_nm: PositiveFloat = 2.5
    position_gain: PositiveFloat = 0.3


class CameraSpec(StrictModel):
    """The RGB camera in the gripper's palm, looking along the fingers (ESP32-CAM-like)."""

    width_px: Annotated[int, Field(ge=16, le=4096)] = 1280
    height_px: Annotated[int, Field(ge=16, le=4096)] = 1024
    hfov_rad: Annotated[float, Field(gt=0.1, lt=3.0)] = math.radians(66.0)
    near_m: PositiveFloat = 0.01
    far_m: PositiveFloat = 3.0


class BoxObstacleSpec(StrictModel):
    """A static box (a shelf board, a pedestal, a table): pose of its centre and full size."""

    name: str
    pose: Pose
    size_m: Vec3
    rgba: tuple[float, float, float, float] = (0.6, 0.5, 0.4, 1.0)


class ContainerSpec(StrictModel):
    """A food container: a source bin to pick from, or a plate, bowl or glass to place into.

    ``pose`` is the centre of the container's inner floor. Box containers use
    ``inner_size_m`` (x, y); round ones use ``inner_diameter_m`` at the floor and
    ``top_diameter_m`` at the rim (a bowl or glass flares toward its rim).
    """

    name: str
    kind: Literal["box", "plate", "bowl", "glass"]
    role: Literal["source", "target"]
    pose: Pose
    inner_size_m: tuple[PositiveFloat, PositiveFloat] | None = None
    inner_diameter_m: PositiveFloat | None = None
    top_diameter_m: PositiveFloat | None = None
    wall_height_m: PositiveFloat
    wall_thickness_m: PositiveFloat = 0.005
    floor_thickness_m: PositiveFloat = 0.005
    lateral_friction: NonNegFloat = 0.5
    rgba: tuple[float, float, float, float] = (0.9, 0.9, 0.9, 1.0)

    @model_validator(mode="after")
    def _size_fits_kind(self) -> ContainerSpec:
        if self.kind == "box" and self.inner_size_m is None:
            raise ValueError("a box container needs inner_size_m")
        if self.kind != "box" and self.inner_diameter_m is None:
            raise ValueError(f"a {self.kind} needs inner_diameter_m")
        return self


class SafetyLimits(StrictModel):
    """Motion limits the planners must respect; per joint where a list is given."""

    joint_lower_rad: list[float]
    joint_upper_rad: list[float]
    max_joint_speed_rad_s: list[PositiveFloat]
    max_joint_acc_rad_s2: list[PositiveFloat]
    max_joint_jerk_rad_s3: list[PositiveFloat]
    max_tcp_speed_m_s: PositiveFloat = 0.5
    workspace_min_m: Vec3 = (-1.0, -1.0, -0.01)
    workspace_max_m: Vec3 = (1.0, 1.0, 1.5)

    @model_validator(mode="after")
    def _consistent(self) -> SafetyLimits:
        n = len(self.joint_lower_rad)
        for name in (
            "joint_upper_rad",
            "max_joint_speed_rad_s",
            "max_joint_acc_rad_s2",
            "max_joint_jerk_rad_s3",
        ):
            if len(getattr(self, name)) != n:
                raise ValueError(f"{name} has {len(getattr(self, name))} values, joint_lower_rad has {n}")
        for i, (lo, hi) in enumerate(zip(self.joint_lower_rad, self.joint_upper_rad, strict=True)):
            if lo >= hi:
                raise ValueError(f"joint {i}: joint_lower_rad {lo} is not below joint_upper_rad {hi}")
        if any(a >= b for a, b in zip(self.workspace_min_m, self.workspace_max_m, strict=True)):
            raise ValueError("workspace_min_m must be below workspace_max_m on every axis")
        return self


class SimSpec(StrictModel):
    """Physics settings of the simulated cell.

    The world steps at ``time_step_s`` in free motion and at the finer ``contact_time_step_s``
    while the scoops are actuated or a guarded move runs: thin plates sliding under flat food
    need the small step, a carried or resting item does not.
    """

    time_step_s: Annotated[float, Field(gt=1e-4, le=0.02)] = 1.0 / 240.0
    contact_time_step_s: Annotated[float, Field(gt=1e-4, le=0.02)] = 1.0 / 480.0
    solver_iterations: Annotated[int, Field(ge=1, le=500)] = 30
    gravity_m_s2: float = -9.81
    control_period_s: Annotated[float, Field(gt=1e-4, le=0.1)] = 1.0 / 240.0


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
