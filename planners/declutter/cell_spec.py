"""The decluttering cell of thesis ch. 5 as data: an arm with a wrist F/T and either the Soft
ScoopGripper or a parallel-jaw gripper, the square workspace on the table, a fixed RGB-D
camera above it, the bin grasped objects are dropped into, limits and physics (m, rad)."""

from __future__ import annotations

from typing import Annotated, Literal

from pydantic import Field, model_validator

from scoopcell.planners.declutter.heightmap import WorkspaceSpec
from scoopcell.planners.grippers.parallel_jaw import ParallelJawSpec
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
from scoopcell.planners.specs import (
    ArmSpec,
    ContainerSpec,
    DepthCameraSpec,
    NonNegFloat,
    PositiveFloat,
    SafetyLimits,
    SimSpec,
    StrictModel,
)

DeclutterGripperSpec = Annotated[SoftScoopGripperSpec | ParallelJawSpec, Field(discriminator="model")]


class DeclutterCellSpec(StrictModel):
    """The cell: ``home_q_rad`` (in ``arm``) holds the hand out of the camera's view; the
    ``bin`` container is where a held object is released."""

    kind: Literal["declutter"] = "declutter"
    name: str
    arm: ArmSpec
    gripper: DeclutterGripperSpec
    workspace: WorkspaceSpec = WorkspaceSpec()
    depth_camera: DepthCameraSpec
    bin: ContainerSpec
    table_friction: NonNegFloat = 0.6
    surface_stiffness_n_m: PositiveFloat = 3000.0
    surface_damping_n_s_m: PositiveFloat = 100.0
    safety: SafetyLimits
    sim: SimSpec = SimSpec()

    @model_validator(mode="after")
    def _cross_checks(self) -> DeclutterCellSpec:
        if len(self.safety.joint_lower_rad) != len(self.arm.home_q_rad):
            raise ValueError("safety limits and arm.home_q_rad have different joint counts")
        return self

    @property
    def gripper_model(self) -> Literal["ssg", "parallel_jaw"]:
        """Which gripper the cell carries."""
        return self.gripper.model
