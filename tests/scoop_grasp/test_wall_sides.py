"""Experiment 2's thesis placement: objects with a side of their footprint flat on the wall,
each distinct orientation in turn."""

from __future__ import annotations

import math

import numpy as np
import trimesh
from hypothesis import given, settings
from hypothesis import strategies as st

from scoopcell.app.config.objects import load_object_set
from scoopcell.app.scoop_grasp.trials import (
    SIDE_YAW_JITTER_RAD,
    load_ssg_trials,
    plan_ssg_trials,
)
from scoopcell.app.scoop_grasp.wall_sides import side_on_wall_yaws
from scoopcell.planners.objects import GraspObject
from tests.conftest import ROOT


def _footprint_on_wall(obj: GraspObject, yaw_rad: float) -> np.ndarray:
    """The footprint's hull vertices (x, y) turned by ``yaw_rad``, the wall side at x = 0."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    foot = (obj.mesh.convex_hull.vertices - obj.com_m)[:, :2] @ np.array([[c, s], [-s, c]])
    return np.asarray(foot - [foot[:, 0].max(), 0.0])


@settings(max_examples=25, deadline=None)
@given(
    sx=st.floats(0.02, 0.2),
    sy=st.floats(0.02, 0.2),
    sz=st.floats(0.02, 0.2),
    turned_rad=st.floats(-math.pi, math.pi),
)
def test_a_box_at_any_yaw_is_laid_with_each_of_its_two_sides_flat_on_the_wall(
    sx: float, sy: float, sz: float, turned_rad: float
) -> None:
    mesh = trimesh.creation.box((sx, sy, sz))
    mesh.apply_transform(trimesh.transformations.rotation_matrix(turned_rad, [0, 0, 1]))
    box = GraspObject("box", 0.1, (), mesh)
    yaws = side_on_wall_yaws(box)
    square = abs(sx - sy) <= 0.002
    assert len(yaws) == (1 if square else 2)
    depths = []
    for yaw in yaws:
        foot = _footprint_on_wall(box, yaw)
        on_wall = foot[np.abs(foot[:, 0]) < 1e-5]
        side_m = float(np.ptp(on_wall[:, 1])) if len(on_wall) > 1 else 0.0
        assert min(abs(side_m - sx), abs(side_m - sy)) < 1e-4  # a whole side on it, not a corner
        depths.append(-float(foot[:, 0].min()))
    if not square:
        assert np.allclose(sorted(depths), sorted((sx, sy)), atol=1e-4)  # 28 or 85 mm out, say


def test_round_objects_have_one_orientation_and_boxes_two() -> None:
    objects = load_object_set()
    assert len(side_on_wall_yaws(objects["chips_can"])) == 1  # standing: a disc's footprint
    assert len(side_on_wall_yaws(objects["metal_bowl"])) == 1
    assert len(side_on_wall_yaws(objects["gelatin_box"])) == 2  # 28 or 85 mm out from the wall
    assert len(side_on_wall_yaws(objects["banana"])) == 2  # along the wall, or end-on


def test_the_thesis_protocol_takes_each_orientation_in_turn() -> None:
    path = ROOT / "config/trials/ssg_exp2_sides.yaml"
    specs = plan_ssg_trials(load_ssg_trials(path), path)
    objects = load_object_set()
    assert {s.placement for s in specs} == {"side_on_wall"}
    for name in ("gelatin_box", "apple"):
        sides = side_on_wall_yaws(objects[name])
        trials = [s for s in specs if s.object == name and s.condition == "wall"]
        assert len(trials) == 9
        for t, spec in enumerate(trials):
            off = math.remainder(spec.yaw_rad - sides[t % len(sides)], 2 * math.pi)
            assert abs(off) <= SIDE_YAW_JITTER_RAD + 1e-9
