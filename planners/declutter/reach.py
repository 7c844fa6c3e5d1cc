"""Whether the arm can run an action at all: its primitive's first pose (the approach above
where it starts, reached by a joint move from home) inside the safety box and reachable within
the joint limits — asked of the arm's own kinematics with the seeds its moves use, so the
answer is the one the arm would give. The policy skips what the arm would refuse instead of
learning, one refusal at a time, where the arm's reach ends."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from scoopcell.planners.declutter.actions import PixelAction
from scoopcell.planners.declutter.heightmap import Heightmap
from scoopcell.planners.kinematics import ArmKinematics, UnreachableError

ApproachPose = Callable[[PixelAction, Heightmap], np.ndarray]


class ReachCheck:
    """``check(action, hm)``: True when the arm reaches ``approach_pose(action, hm)``
    (T_world_tcp) from ``q_home_rad``, inside the box ``workspace_min_m``..``workspace_max_m``
    (world, m)."""

    def __init__(
        self,
        kin: ArmKinematics,
        approach_pose: ApproachPose,
        q_home_rad: np.ndarray,
        workspace_min_m: tuple[float, float, float],
        workspace_max_m: tuple[float, float, float],
    ) -> None:
        self.kin, self.approach_pose = kin, approach_pose
        self.q_home_rad = np.asarray(q_home_rad, dtype=float)
        self.lo, self.hi = np.asarray(workspace_min_m), np.asarray(workspace_max_m)

    def __call__(self, action: PixelAction, hm: Heightmap) -> bool:
        """Whether the arm would start ``action`` chosen on ``hm``."""
        T = self.approach_pose(action, hm)
        p = T[:3, 3]
        if np.any(p < self.lo) or np.any(p > self.hi):
            return False
        try:
            self.kin.ik(T, self.q_home_rad)
        except UnreachableError:
            return False
        return True
