"""The decluttering primitives as one Protocol per gripper family: a grasp or a push at a
heightmap action, the release of what is held over the bin, the way home. Each gripper's
primitives are a class behind it, chosen by the cell file's gripper (``ssg_primitives``,
``parallel_jaw_primitives``)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from scoopcell.planners.declutter.actions import PixelAction
from scoopcell.planners.declutter.heightmap import Heightmap


@dataclass(frozen=True)
class ActionOutcome:
    """What a primitive did: whether the arm could run it (``reason`` when not), and for a
    grasp the hand's own verdict (``motor_success``: the finger motor's load and position, as
    the real hand judges it) with the readings it came from."""

    primitive: str
    executed: bool
    motor_success: bool = False
    reason: str | None = None
    details: dict[str, float] = field(default_factory=dict)


class DeclutterPrimitives(Protocol):
    """A gripper's primitives over the Arm and hand interfaces. ``grasp`` ends with the hand
    lifted above the workspace (holding or not); ``release`` lets go over the bin when
    ``over_bin``, else where the hand is; ``home`` takes the arm out of the camera's view."""

    def grasp(self, action: PixelAction, hm: Heightmap) -> ActionOutcome: ...

    def push(self, action: PixelAction, hm: Heightmap) -> ActionOutcome: ...

    def approach_pose(self, action: PixelAction, hm: Heightmap) -> np.ndarray:
        """T_world_tcp the arm first goes to (a joint move from home) to run ``action``."""
        ...

    def release(self, over_bin: bool) -> None: ...

    def home(self) -> None: ...

    def tcp_m(self) -> np.ndarray:
        """The TCP's position (world, m)."""
        ...
