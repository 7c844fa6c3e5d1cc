"""The Soft ScoopGripper bench of thesis ch. 3 as validated data: the arm with the SSG on its
flange, a table with a wall, an RGB-D camera overlooking the table and a drop-off box.
"""

from __future__ import annotations

from scoopcell.planners.bench_spec import ArmBenchSpec
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
from scoopcell.planners.specs import DepthCameraSpec, Pose


class SsgCellSpec(ArmBenchSpec):
    """The SSG bench: the arm with the SSG on its flange (``ArmBenchSpec`` for the rest)."""

    gripper: SoftScoopGripperSpec = SoftScoopGripperSpec()


__all__ = ["DepthCameraSpec", "Pose", "SoftScoopGripperSpec", "SsgCellSpec"]
