"""The physical description of a cell and its food items, as validated, immutable data.

These models are the shared geometry of scoopcell: the simulation builds its world from them,
the planners take obstacles and limits from them, and the behaviors read item sizes from them.
They are pure data (pydantic), loaded from YAML by ``app.config``. Units are in the field names
(``_m`` metres, ``_rad`` radians, ``_kg`` kilograms, ``_n`` newtons, ``_s`` seconds). All poses
are in the world frame ``W`` (table top at z = 0, x away from the robot's front) unless a field
says otherwise.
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
    finger_drop_m: PositiveFloat = 0.07
    flat_sweep_rad: Annotated[float, Field(gt=0.0, lt=1.2)] = math.radians(35.0)
    max_open_rad: Annotated[float, Field(gt=0.0, lt=1.6)] = math.radians(60.0)
    hinge_stiffness_nm_per_rad: PositiveFloat = 1.2
    hinge_preload_nm: NonNegFloat = 0.05
    hinge_max_deflection_rad: PositiveFloat = 0.6
    tendon_ratio: PositiveFloat = 1.0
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


class CellSpec(StrictModel):
    """A whole cell: arm, gripper, camera, fixed furniture, containers and safety limits."""

    name: str
    arm: ArmSpec
    gripper: DoubleScoopGripperSpec
    camera: CameraSpec = CameraSpec()
    furniture: list[BoxObstacleSpec] = []
    containers: list[ContainerSpec]
    safety: SafetyLimits
    sim: SimSpec = SimSpec()

    @model_validator(mode="after")
    def _cross_checks(self) -> CellSpec:
        names = [c.name for c in self.containers]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ValueError(f"container names must be unique, repeated: {sorted(dup)}")
        dof = len(self.arm.home_q_rad)
        if len(self.safety.joint_lower_rad) != dof:
            raise ValueError(
                f"safety limits are for {len(self.safety.joint_lower_rad)} joints, the arm has {dof}"
            )
        for i, q in enumerate(self.arm.home_q_rad):
            if not self.safety.joint_lower_rad[i] <= q <= self.safety.joint_upper_rad[i]:
                raise ValueError(f"arm.home_q_rad[{i}] = {q} is outside the safety joint limits")
        return self

    def container(self, name: str) -> ContainerSpec:
        """The container called ``name``; KeyError naming the known ones otherwise."""
        for c in self.containers:
            if c.name == name:
                return c
        raise KeyError(
            f"no container {name!r} in cell {self.name!r} (known: {[c.name for c in self.containers]})"
        )


class ItemCompliance(StrictModel):
    """How soft a food item is: Bullet's contact stiffness and damping, and its damage force."""

    contact_stiffness_n_m: PositiveFloat
    contact_damping_n_s_m: PositiveFloat
    damage_force_n: PositiveFloat


class ItemSpec(StrictModel):
    """One kind of food item: shape, size, mass, surface and colour.

    Shapes: ``sphere`` (radius_m), ``cylinder`` lying on its side (radius_m, length_m),
    ``disc`` lying flat (radius_m, thickness_m, edge_radius_m) and ``box`` (size_m).
    """

    shape: Literal["sphere", "cylinder", "disc", "box"]
    radius_m: PositiveFloat | None = None
    length_m: PositiveFloat | None = None
    thickness_m: PositiveFloat | None = None
    edge_radius_m: NonNegFloat = 0.0
    size_m: Vec3 | None = None
    mass_kg: Annotated[float, Field(gt=0.0, le=1.0)]
    lateral_friction: Annotated[float, Field(ge=0.0, le=3.0)]
    rolling_friction: Annotated[float, Field(ge=0.0, le=0.1)] = 0.0
    spinning_friction: Annotated[float, Field(ge=0.0, le=0.1)] = 0.0
    restitution: Annotated[float, Field(ge=0.0, le=1.0)] = 0.05
    compliance: ItemCompliance
    colour_rgb: tuple[
        Annotated[int, Field(ge=0, le=255)],
        Annotated[int, Field(ge=0, le=255)],
        Annotated[int, Field(ge=0, le=255)],
    ]
    source: str = ""

    @model_validator(mode="after")
    def _dims_fit_shape(self) -> ItemSpec:
        needed = {
            "sphere": ("radius_m",),
            "cylinder": ("radius_m", "length_m"),
            "disc": ("radius_m", "thickness_m"),
            "box": ("size_m",),
        }[self.shape]
        missing = [f for f in needed if getattr(self, f) is None]
        if missing:
            raise ValueError(f"a {self.shape} item needs {', '.join(missing)}")
        if (
            self.shape == "disc"
            and self.thickness_m is not None
            and 2 * self.edge_radius_m > self.thickness_m
        ):
            raise ValueError("edge_radius_m must be at most half of thickness_m")
        return self

    @property
    def footprint_m(self) -> tuple[float, float]:
        """Extent on the floor (long side, short side) in metres, as the camera sees it."""
        if self.shape == "sphere" or self.shape == "disc":
            d = 2 * float(self.radius_m or 0.0)
            return (d, d)
        if self.shape == "cylinder":
            return (float(self.length_m or 0.0), 2 * float(self.radius_m or 0.0))
        sx, sy, _ = self.size_m or (0.0, 0.0, 0.0)
        return (max(sx, sy), min(sx, sy))

    @property
    def footprint_box_m2(self) -> float:
        """Area of the rectangle around the item's outline seen from above (m²): what each
        further touching item adds to a pile's outline."""
        long_m, short_m = self.footprint_m
        return long_m * short_m

    @property
    def top_area_m2(self) -> float:
        """Area of the item's outline seen from above (m²)."""
        long_m, short_m = self.footprint_m
        if self.shape in ("sphere", "disc"):
            return math.pi * long_m * long_m / 4.0
        return long_m * short_m

    @property
    def height_m(self) -> float:
        """Height of the item resting on the floor, in metres."""
        if self.shape in ("sphere", "cylinder"):
            return 2 * float(self.radius_m or 0.0)
        if self.shape == "disc":
            return float(self.thickness_m or 0.0)
        return float((self.size_m or (0.0, 0.0, 0.0))[2])


class ItemCatalogue(StrictModel):
    """The items file: every food item the cell knows, by name."""

    items: dict[str, ItemSpec]

    def get(self, name: str) -> ItemSpec:
        """The item called ``name``; KeyError naming the known items otherwise."""
        try:
            return self.items[name]
        except KeyError:
            raise KeyError(f"unknown item {name!r} (known: {sorted(self.items)})") from None
