"""The primitives grasp's settings for an SSG bench file: what the executor reads from the
cell (the arm's base, the wall, the drop-off, the hand's fingers) rather than from defaults.
In the composition root: the bench file is the scoop-grasp system's, the grasp the
primitives system's."""

from __future__ import annotations

from scoopcell.app.scoop_grasp.bench_file import SsgCellFile
from scoopcell.app.scoop_grasp.run import dropoff_pose
from scoopcell.behaviors.primitives.executor import PrimitiveGraspSettings


def grasp_settings(
    cell: SsgCellFile, seed: int, primitive_index: int | None = None
) -> PrimitiveGraspSettings:
    """The primitives grasp's settings for this bench: the object frame's sign from its arm's
    base, the cloud cropped in front of the wall, the carry to its drop-off, the fingers'
    height above the scoop from the hand's spec."""
    base = cell.arm.base_pose.xyz_m
    return PrimitiveGraspSettings(
        seed=seed,
        arm_base_xy_m=(base[0], base[1]),
        workspace_hi_m=(min(cell.wall_face_x_m() - 0.02, 0.85), 0.27, 0.35),
        dropoff_pose=dropoff_pose(cell),
        primitive_index=primitive_index,
        scoop_length_m=cell.gripper.scoop_length_m,
        scoop_width_m=cell.gripper.scoop_width_m,
        finger_underside_m=cell.gripper.palm_height_m,
    )
