"""The tray cell and its food items as validated, immutable data (thesis ch. 8): the simulation
builds its world from them, the planners take obstacles and limits from them, and the behaviors
read item sizes from them. Units in the field names; poses in the world frame ``W``.
"""

from __future__ import annotations

import math
from typing import Annotated, Literal

from pydantic import Field, model_validator

from scoopcell.planners.grippers.dsg import DoubleScoopGripperSpec
from scoopcell.planners.specs import (
    ArmSpec,
    BoxObstacleSpec,
    CameraSpec,
    ContainerSpec,
    NonNegFloat,
    PositiveFloat,
    SafetyLimits,
    SimSpec,
    StrictModel,
    Vec3,
)


class CellSpec(StrictModel):
    """A whole cell: arm, gripper, camera, fixed furniture, containers and safety limits."""

    name: str
    arm: ArmSpec
    gripper: DoubleScoopGripperSpec
    camera: CameraSpec = CameraSpec()
    furniture: list[BoxObstacleSpec] = Field(default_factory=list)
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
    ``disc`` lying flat (radius_m, thickness_m, edge_radius_m) and ``box`` (size_m,
    edge_radius_m). A box's edges are rounded by ``edge_radius_m``; not given, by 2 mm (at
    most a fifth of its smallest side): no food is cut sharper, and a perfectly sharp edge
    resting flush on the floor leaves a scoop's wedge no way under it (in the simulation the
    solver jams the wedge against it at tens of newtons).
    """

    shape: Literal["sphere", "cylinder", "disc", "box"]
    radius_m: PositiveFloat | None = None
    length_m: PositiveFloat | None = None
    thickness_m: PositiveFloat | None = None
    edge_radius_m: NonNegFloat | None = None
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
            and 2 * self.edge_rounding_m > self.thickness_m
        ):
            raise ValueError("edge_radius_m must be at most half of thickness_m")
        if self.shape == "box" and self.size_m is not None and 2 * self.edge_rounding_m > min(self.size_m):
            raise ValueError("edge_radius_m must be at most half of the box's smallest side")
        return self

    @property
    def edge_rounding_m(self) -> float:
        """The radius its edges are rounded by (m): ``edge_radius_m``, else 2 mm for a box (at
        most a fifth of its smallest side) and none for the other shapes."""
        if self.edge_radius_m is not None:
            return float(self.edge_radius_m)
        if self.shape == "box" and self.size_m is not None:
            return min(0.002, 0.2 * min(self.size_m))
        return 0.0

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

    @property
    def side_contact_height_m(self) -> float:
        """How high above the floor a near-upright plate touches the item's side (m): a round
        profile (sphere, lying cylinder) at its widest, half its height; a flat side (box,
        disc) up to its top edge."""
        return self.height_m / 2 if self.shape in ("sphere", "cylinder") else self.height_m


class ItemCatalogue(StrictModel):
    """The items file: every food item the cell knows, by name."""

    items: dict[str, ItemSpec]

    def get(self, name: str) -> ItemSpec:
        """The item called ``name``; KeyError naming the known items otherwise."""
        try:
            return self.items[name]
        except KeyError:
            raise KeyError(f"unknown item {name!r} (known: {sorted(self.items)})") from None
