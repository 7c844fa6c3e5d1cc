"""The lift after a scoop grasp: down a wall the hand first leaves the wall's face (the object
it presses there would drag on it and be pulled out of the fingers), backs off up the slide,
then rises straight up."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

from scoopcell.behaviors.scoop_grasp.executor import ScoopGrasp, ScoopGraspSettings
from scoopcell.devices.interfaces import MoveResult
from scoopcell.planners.grippers.ssg import SoftScoopGripperGeometry
from scoopcell.planners.scoop_grasp.poses import ScoopGraspPoses


class RecordingArm:
    """An arm that goes wherever it is sent and remembers each straight-line target."""

    def __init__(self, T_world_tcp: np.ndarray) -> None:
        self.T = T_world_tcp.copy()
        self.lines: list[np.ndarray] = []

    def tcp_pose(self) -> np.ndarray:
        return self.T.copy()

    def move_linear(self, T: np.ndarray, speed_m_s: float, **_: Any) -> MoveResult:
        self.lines.append(np.asarray(T).copy())
        self.T = np.asarray(T).copy()
        return MoveResult("done", 0.1, np.zeros(7), self.T.copy())


def _wall_slide_end() -> tuple[np.ndarray, np.ndarray]:
    """A TCP pose at the end of a slide down a wall whose face looks along −x (the arm's
    side), the slide's direction −z; and that normal."""
    n = np.array([-1.0, 0.0, 0.0])
    T = np.eye(4)
    T[:3, 0] = [0.0, 0.0, -1.0]  # the slide's direction
    T[:3, 2] = -n  # the scoop's back on the wall
    T[:3, 1] = np.cross(T[:3, 2], T[:3, 0])
    T[:3, 3] = [0.73, 0.0, 0.05]
    return T, n


@pytest.mark.parametrize("clear_m", [0.002, 0.01])
def test_down_a_wall_the_hand_leaves_the_wall_before_it_rises(clear_m: float) -> None:
    T_end, n = _wall_slide_end()
    arm = RecordingArm(T_end)
    settings = ScoopGraspSettings(plane="wall", lift_clear_m=clear_m, back_off_m=0.02, lift_m=0.15)
    grasp = ScoopGrasp(arm, None, None, SoftScoopGripperGeometry(), settings)  # type: ignore[arg-type]
    grasp._poses = ScoopGraspPoses(T_end, T_end, T_end, 0.1, n)
    assert grasp._do_lift() == ("succeeded", None)
    back_off, lift = arm.lines
    step = back_off[:3, 3] - T_end[:3, 3]
    assert step @ n == pytest.approx(clear_m)  # off the wall's face, toward the arm
    assert step[2] == pytest.approx(0.02)  # up the wall: against the slide
    rise = lift[:3, 3] - back_off[:3, 3]
    assert rise == pytest.approx([0.0, 0.0, 0.15])
    assert np.allclose(lift[:3, :3], T_end[:3, :3])  # the hand keeps its orientation
