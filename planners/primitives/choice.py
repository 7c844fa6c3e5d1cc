"""What the primitives grasp executes: the pre-grasp in the world, the dovetails, the approach
path ending there, and where it came from — and the Protocol of whatever chooses it (the
learned primitives, ``planners.primitives.library``; the synthetic demonstrator's users)."""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Protocol

import numpy as np

from scoopcell.planners.primitives.object_model import ObjectFrame


class NoPrimitive(ValueError):
    """No primitive (or no demonstrated strategy) applies to this object."""


@dataclass(frozen=True)
class GraspChoice:
    """A chosen grasp: T_world_pregrasp (4×4, the hand H when the fingers close), the dovetail
    angles (rad, right and left), the approach path (n, 4, 4) of hand poses in the world
    ending at the pre-grasp, the strategy (A, B, C), the object's class and the primitive's
    name, and the object properties d it was computed for (m)."""

    T_world_pregrasp: np.ndarray
    dovetails_rad: tuple[float, float]
    path_world: np.ndarray
    strategy: str
    object_class: str
    primitive: str
    d: np.ndarray = field(default_factory=lambda: np.zeros(0))


class GraspChooser(Protocol):
    """Chooses a grasp for a perceived object."""

    def choose(
        self, frame: ObjectFrame, points_world_m: np.ndarray, primitive_index: int | None
    ) -> GraspChoice:
        """The grasp for the object of ``frame`` (its cloud ``points_world_m``); ``primitive_index``
        picks one of the class's primitives (None: the chooser's own pick). NoPrimitive when
        none applies."""
        ...
