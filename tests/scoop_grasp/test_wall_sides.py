"""Experiment 2's thesis placement: objects on each face they may rest on, with a side of their
footprint flat on the wall, each distinct orientation in turn."""

from __future__ import annotations

import dataclasses
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from scoopcell.app.config.objects import load_object_set
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.app.scoop_grasp.trials import (
    SIDE_YAW_JITTER_RAD,
    THESIS_TABLE_3_4,
    load_ssg_trials,
    place_trial_object,
    plan_ssg_trials,
)
from scoopcell.app.scoop_grasp.wall_sides import side_on_wall_yaws, wall_orientations
from scoopcell.planners.objects import GraspObject
from scoopcell.planners.resting_poses import resting_poses, turned_object
from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell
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


def test_the_thesis_protocol_runs_the_thesis_count_of_trials_of_each_orientation_in_turn() -> None:
    path = ROOT / "config/trials/ssg_exp2.yaml"
    specs = plan_ssg_trials(load_ssg_trials(path), path)
    objects = load_object_set()
    assert {s.placement for s in specs} == {"side_on_wall"}
    for name, (_, wall, table) in THESIS_TABLE_3_4.items():  # "3/6": 6 trials of the banana
        for cond, thesis in (("wall", wall), ("table", table)):
            trials = [s for s in specs if s.object == name and s.condition == cond]
            assert len(trials) == int(thesis.split("/")[1]), (name, cond)
    orients = wall_orientations(objects["gelatin_box"])
    trials = [s for s in specs if s.object == "gelatin_box" and s.condition == "wall"]
    heights = set()
    for t, spec in enumerate(trials):
        R, yaw = orients[t % len(orients)]
        assert np.allclose(np.reshape(spec.rest_rotation or np.eye(3).ravel(), (3, 3)), R)
        assert abs(math.remainder(spec.yaw_rad - yaw, 2 * math.pi)) <= SIDE_YAW_JITTER_RAD + 1e-9
        turned = turned_object(objects["gelatin_box"], R)
        heights.add(round(float(turned.mesh.extents[2]) * 1e3))
    assert heights == {28, 73, 85}  # stood on each of its three faces


@settings(max_examples=20, deadline=None)
@given(sizes=st.lists(st.floats(0.02, 0.2), min_size=3, max_size=3))
def test_a_box_rests_on_each_of_its_distinct_faces_and_a_container_only_upright(sizes: list[float]) -> None:
    # Faces within resting_poses' same_within_m (5 mm) of each other stand alike: one pose.
    assume(min(abs(a - b) for i, a in enumerate(sizes) for b in sizes[i + 1 :]) > 0.006)
    box = GraspObject("box", 0.1, (), trimesh.creation.box(sizes))
    poses = resting_poses(box)
    assert np.allclose(poses[0], np.eye(3))  # its own pose first
    heights = [float(turned_object(box, R).mesh.extents[2]) for R in poses]
    assert heights[0] == pytest.approx(sizes[2], abs=1e-6)
    assert any(abs(h - min(sizes)) < 1e-6 for h in heights)  # flat on its largest face
    for h in heights:  # each pose a face down, none twice
        assert min(abs(h - s) for s in sizes) < 1e-6
        assert sum(abs(h - g) < 0.005 for g in heights) == 1 or len({round(s, 3) for s in sizes}) < 3
    for R in poses:  # a face down: resting on the floor, a rotation
        assert np.allclose(R @ R.T, np.eye(3), atol=1e-9)
        assert turned_object(box, R).mesh.bounds[0][2] == pytest.approx(0.0, abs=1e-9)
    assert len(resting_poses(dataclasses.replace(box, keep_upright=True))) == 1


def test_a_trial_stands_the_clamp_on_each_face_against_the_wall_and_it_stays_there(tmp_path: Path) -> None:
    path = ROOT / "config/trials/ssg_exp2.yaml"
    specs = [s for s in plan_ssg_trials(load_ssg_trials(path), path) if s.object == "spring_clamp"]
    cell = load_ssg_cell(ROOT / "config/cells/ssg_iiwa.yaml")
    heights_mm = set()
    for spec in specs[:6]:  # the six orientations, one trial each
        sim = build_ssg_sim_cell(cell, seed=spec.seed, cache_dir=tmp_path / "models")
        try:
            placed = place_trial_object(sim, cell, spec)
            lo, hi = sim.world.bc.getAABB(placed.body)
            heights_mm.add(round((hi[2] - lo[2]) * 1e3 / 5) * 5)  # AABB margins: to 5 mm
            assert hi[0] == pytest.approx(cell.wall_face_x_m(), abs=0.006)  # against the wall
            sim.world.advance(1.0)
            _, hi2 = sim.world.bc.getAABB(placed.body)
            assert hi2[2] == pytest.approx(hi[2], abs=0.003)  # still standing as placed
        finally:
            sim.close()
    assert len(heights_mm) == 3  # on its 27, 90 and 115 mm sides
