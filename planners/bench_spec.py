"""A grasp bench as validated data, whatever hand it carries: the arm, a table with a wall, an
RGB-D camera overlooking the table and a drop-off box (the SSG bench of thesis ch. 3 and the
SoftHand bench of ch. 6 add their hands)."""

from __future__ import annotations

from pydantic import Field, model_validator

from scoopcell.planners.specs import (
    ArmSpec,
    BoxObstacleSpec,
    ContainerSpec,
    DepthCameraSpec,
    NonNegFloat,
    PositiveFloat,
    SafetyLimits,
    SimSpec,
    StrictModel,
)


class ArmBenchSpec(StrictModel):
    """A grasp bench without its hand: arm, table (z = 0), furniture (the wall), the drop-off
    box (a container), the RGB-D camera, limits and physics settings. ``object_area_xy_m`` is
    where trial objects are put on the table; ``wall`` names the furniture box objects lean on
    (its face toward −x is the wall surface). A bench's spec adds its hand as ``gripper``."""

    name: str
    arm: ArmSpec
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
    def _cross_checks(self) -> ArmBenchSpec:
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
