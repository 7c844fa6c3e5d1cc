"""The fitted primitives of one object model (bounding box or shape) with the strategies'
trajectory models, as a ``GraspChooser``: the object's class (the box mixture's component, or
the shape a classifier names), the class's primitive, GMR for the pre-grasp from d, GMR for
the path over t, both in the world."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from scoopcell.planners.primitives.choice import GraspChoice, NoPrimitive
from scoopcell.planners.primitives.object_model import SHAPES, ObjectFrame, Shape, shape_properties
from scoopcell.planners.primitives.pregrasp import hand_pose
from scoopcell.planners.primitives.primitive_model import Approach, BoxClasses, Primitive
from scoopcell.planners.primitives.trajectories import TrajectoryModel

ShapeClassifier = Callable[[np.ndarray, ObjectFrame], Shape]


@dataclass(frozen=True)
class PrimitiveModels:
    """One object model's primitives per class, its box classes (bounding box only), and the
    trajectory model of each strategy."""

    approach: Approach
    primitives: dict[str, list[Primitive]]
    trajectories: dict[str, TrajectoryModel]
    box_classes: BoxClasses | None = None
    max_dovetail_rad: float = 2.0

    def to_json(self) -> dict[str, Any]:
        """Plain data for a model file."""
        return {
            "approach": self.approach,
            "box_classes": None if self.box_classes is None else self.box_classes.mixture.to_json(),
            "primitives": {c: [p.to_json() for p in ps] for c, ps in self.primitives.items()},
            "trajectories": {s: t.to_json() for s, t in self.trajectories.items()},
        }

    @classmethod
    def from_json(cls, data: dict[str, Any]) -> PrimitiveModels:
        """The inverse of ``to_json``."""
        from scoopcell.planners.mixtures import MixtureFit

        boxes = data.get("box_classes")
        return cls(
            approach=data["approach"],
            primitives={c: [Primitive.from_json(p) for p in ps] for c, ps in data["primitives"].items()},
            trajectories={s: TrajectoryModel.from_json(t) for s, t in data["trajectories"].items()},
            box_classes=None if boxes is None else BoxClasses(MixtureFit.from_json(boxes)),
        )


def above_table(
    T_object_hand: np.ndarray, scoop_length_m: float, scoop_width_m: float, min_tip_height_m: float
) -> np.ndarray:
    """The pre-grasp raised where its scoop's tip (or, for a hand on its side, the scoop's lower
    edge) would be deeper in the table (z = 0 of {O}) than ``min_tip_height_m``."""
    T = np.array(T_object_hand, dtype=float)
    corners = np.array(
        [[s * scoop_length_m / 2, w * scoop_width_m / 2, 0.0] for s in (-1, 1) for w in (-1, 1)]
    )
    lowest = float(np.min(corners @ T[:3, :3].T[:, 2] + T[2, 3]))
    if lowest < min_tip_height_m:
        T[2, 3] += min_tip_height_m - lowest
    return T


@dataclass
class PrimitivesChooser:
    """A ``GraspChooser`` over fitted ``PrimitiveModels``; the shape model asks ``classify``
    (the voxel CNN) which shape the object's cloud is."""

    models: PrimitiveModels
    classify: ShapeClassifier | None = None
    path_samples: int = 20
    scoop_length_m: float = 0.101
    scoop_width_m: float = 0.070
    min_tip_height_m: float = -0.004  # the scoop's tip may press the table this deep, no deeper
    last_class: str | None = field(default=None, init=False)

    def object_class(self, frame: ObjectFrame, points_world_m: np.ndarray) -> tuple[str, np.ndarray]:
        """The object's class and its properties d (m). A box whose most responsible class had
        too few demonstrations for a primitive takes the next class that has one (the box
        mixture's components overlap: an object may belong to several, as in Table 4.1)."""
        if self.models.approach == "bbox":
            assert self.models.box_classes is not None
            ranked = self.models.box_classes.ranked(frame.lwh_m)
            with_primitives = [c for c in ranked if self.models.primitives.get(c)]
            return (with_primitives or ranked)[0], np.asarray(frame.lwh_m)
        if self.classify is None:
            raise NoPrimitive("the shape model needs a shape classifier (the voxel CNN)")
        shape = self.classify(points_world_m, frame)
        if shape not in SHAPES:
            raise NoPrimitive(f"the classifier named no known shape: {shape!r}")
        return shape, shape_properties(shape, frame.lwh_m)

    def choose(
        self, frame: ObjectFrame, points_world_m: np.ndarray, primitive_index: int | None
    ) -> GraspChoice:
        """The class's primitive ``primitive_index`` (None: the one fitted on most
        demonstrations) at the pre-grasp GMR gives for this object."""
        cls, d = self.object_class(frame, points_world_m)
        self.last_class = cls
        prims = self.models.primitives.get(cls, [])
        if not prims:
            raise NoPrimitive(f"class {cls} has no primitive (too few demonstrations)")
        if primitive_index is None:
            prim = max(prims, key=lambda p: p.n_demos)
        elif 0 <= primitive_index < len(prims):
            prim = prims[primitive_index]
        else:
            raise NoPrimitive(f"class {cls} has {len(prims)} primitives, not {primitive_index + 1}")
        p = prim.pregrasp(d)
        T_object_hand, dovetails = hand_pose(p)
        T_object_hand = above_table(
            T_object_hand, self.scoop_length_m, self.scoop_width_m, self.min_tip_height_m
        )
        lim = self.models.max_dovetail_rad
        dovetails = (float(np.clip(dovetails[0], -lim, lim)), float(np.clip(dovetails[1], -lim, lim)))
        T_pre = frame.T_world_object @ T_object_hand
        traj = self.models.trajectories.get(prim.strategy)
        if traj is None:
            raise NoPrimitive(f"no trajectory model for strategy {prim.strategy}")
        return GraspChoice(
            T_pre, dovetails, traj.world_path(T_pre, self.path_samples), prim.strategy, cls, prim.name, d
        )
