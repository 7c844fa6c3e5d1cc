"""The SSG grasp analysis (grasp matrix, GII) on cases with known answers, the GA's
reproducibility, and the thesis's Table 3.2 effect: f_o2 gives smaller, more repeatable d."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import trimesh

from scoopcell.app.config.objects import load_object_set
from scoopcell.planners.genetic import maximise
from scoopcell.planners.grasp_quality import gii, gii_batch, grasp_matrix, grasp_matrix_batch
from scoopcell.planners.objects import GraspObject
from scoopcell.planners.scoop_grasp.plan import (
    VARIABLES,
    BenchBounds,
    ScoopGraspBounds,
    ScoopGraspModel,
    plan_scoop_grasp,
)
from tests.conftest import run_cli


def test_gii_of_symmetric_sphere_grasps_is_the_analytic_value() -> None:
    # Any contact set on a sphere with Σ r rᵀ ∝ I (six axis points, a tetrahedron) gives
    # G Gᵀ = diag(k, 2k/3) with the moments scaled by the radius: GII = √(2/3).
    axes = np.vstack([np.eye(3), -np.eye(3)]) * 0.04
    tetra = np.array([[1, 1, 1], [1, -1, -1], [-1, 1, -1], [-1, -1, 1]]) / math.sqrt(3) * 0.04
    for c in (axes, tetra):
        assert gii(grasp_matrix(c, -c, np.zeros(3))) == pytest.approx(math.sqrt(2 / 3), abs=1e-9)
    # Three contacts 120° apart on the equator: hard finger √(1/2); with torsion (soft finger) 1.
    a = np.radians([0, 120, 240])
    eq = np.stack([np.cos(a), np.sin(a), np.zeros(3)], 1)
    assert gii(grasp_matrix(eq, -eq, np.zeros(3))) == pytest.approx(math.sqrt(0.5), abs=1e-9)
    assert gii(grasp_matrix(eq, -eq, np.zeros(3), "soft_finger")) == pytest.approx(1.0, abs=1e-9)


def test_degenerate_contact_sets_give_gii_zero() -> None:
    c = np.array([[0.05, 0, 0], [-0.05, 0, 0]])
    assert gii(grasp_matrix(c[:1], -c[:1], np.zeros(3))) == pytest.approx(0.0, abs=1e-9)
    assert gii(grasp_matrix(c, -c, np.zeros(3))) == pytest.approx(
        0.0, abs=1e-9
    )  # collinear: no torque about x
    line = np.stack([np.linspace(-0.05, 0.05, 5), np.zeros(5), np.zeros(5)], 1)
    assert gii(grasp_matrix(line, np.tile([0, 0, 1.0], (5, 1)), np.zeros(3))) == pytest.approx(0.0, abs=1e-9)


def test_batch_matches_single() -> None:
    rng = np.random.default_rng(3)
    C = rng.normal(size=(7, 3, 3)) * 0.03
    single = [gii(grasp_matrix(c, -c, np.zeros(3), scale_m=0.05)) for c in C]
    assert gii_batch(grasp_matrix_batch(C, np.zeros(3), 0.05)) == pytest.approx(single, abs=1e-9)


def test_ga_is_reproducible_and_finds_a_known_maximum() -> None:
    def f(X: np.ndarray) -> np.ndarray:
        return -np.sum((X - 0.3) ** 2, axis=1)

    a = maximise(f, np.full(3, -1.0), np.ones(3), seed=5)
    b = maximise(f, np.full(3, -1.0), np.ones(3), seed=5)
    assert np.array_equal(a.x, b.x) and a.fitness == b.fitness and a.generations == b.generations
    assert np.allclose(a.x, 0.3, atol=0.15)
    c = maximise(f, np.full(3, -1.0), np.ones(3), seed=6)
    assert not np.array_equal(a.x, c.x)


def test_closure_touches_the_object_and_scores_a_centred_box() -> None:
    model = ScoopGraspModel(load_object_set()["gelatin_box"])
    x = np.array([[0.0, 0.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, 0.0]])
    x[1, 3] = np.pi / 2  # the same box turned a quarter: its 85 mm side along the scoop
    e = model.evaluate(x)
    assert e["contacts"][0] == 3  # the scoop and both fingers
    assert e["contacts"][1] == 1  # 28 mm wide now: the fingers close beside it
    assert e["gii"][0] > 0.1 and e["gii"][1] == 0.0
    assert e["area_ratio"][1] > e["area_ratio"][0] > 0.0  # 85 x 28 mm of its foot on the scoop, not 28 x 70


def test_poses_that_push_the_object_aside_or_leave_it_overhanging_are_infeasible() -> None:
    """A long object (the 215 mm screwdriver, lying along its x) is scooped across its length;
    crossed obliquely, the scoop's blunt side edge meets it first; taken end-on, its centre
    lies beyond the tip (it would tip off); a box pushed out to the tip likewise."""
    screwdriver = ScoopGraspModel(load_object_set()["screwdriver"])
    across, oblique, end_on = (np.array([0.0, 0.0, 0.01, g, 0.0]) for g in (np.pi / 2, np.pi / 4, 0.0))
    end_on[2] = 0.06  # as near as the palm lets it come
    e = screwdriver.evaluate(np.stack([across, oblique, end_on]))
    assert e["feasible"].tolist() == [True, False, False]
    assert e["gii"][1] == e["gii"][2] == 0.0
    box = ScoopGraspModel(load_object_set()["gelatin_box"])
    assert box.evaluate(np.array([[0.0, 0.0, 0.06, 0.0, 0.0]]))["feasible"].tolist() == [False]


def test_down_a_wall_no_feasible_pose_has_the_straight_fingers_in_the_object() -> None:
    """Down a wall the fingers slide extended, 85 mm off the wall: a pose that ends with them
    inside an object standing out further (the 182 mm pasta pack, on its 65 x 114 mm face on
    the wall) is one where they landed on it and the slide stopped short. Checked against
    the exact distance of each straight finger's axis to the box."""
    obj = load_object_set()["pasta_pack"]  # in the wall's frame: z out of the wall
    loose = ScoopGraspModel(obj, carried_on_scoop=False)
    strict = ScoopGraspModel(obj, carried_on_scoop=False, fingers_clear_on_slide=True)
    lo, hi = ScoopGraspBounds(d_m=(0.0, 0.15), gamma_rad=(-math.pi / 6, math.pi / 6)).arrays()
    X = np.random.default_rng(7).uniform(lo, hi, size=(400, 5))
    was, now = loose.evaluate(X)["feasible"], strict.evaluate(X)["feasible"]
    assert not (now & ~was).any()  # the rule only removes poses
    assert (was & ~now).sum() > 20  # and here it removes many
    straight = strict.to_object(X, strict.finger_points(X))[:, :, 0].reshape(len(X), -1, 3)
    lo_m, hi_m = obj.mesh.bounds  # a box: its exact distance, not the planner's planes
    q = np.abs(straight - (lo_m + hi_m) / 2) - (hi_m - lo_m) / 2
    dist = np.linalg.norm(np.maximum(q, 0.0), axis=-1) + np.minimum(q.max(axis=-1), 0.0)
    nearest = dist.min(axis=1)
    half = strict.geometry.finger_width_m / 2
    assert (nearest[now] > half).all()  # every pose kept: both fingers clear of it
    # every pose dropped: a finger within a phalanx's half-thickness of it (√3 of that off a corner)
    assert (nearest[was & ~now] <= half * math.sqrt(3) + 1e-9).all()


def test_down_a_wall_the_plan_keeps_the_hand_above_the_table_the_object_stands_on() -> None:
    """Down a wall the slide ends where the straight fingertips or the scoop meet the table:
    a plan with the scoop's centre level with a standing mug's (d = 0) is one the bench
    cannot take (it stops 2 cm higher, and one finger then misses the mug). In the wall's
    frame x points down: the table is the plane x = the mug's lowest point."""
    mesh = trimesh.creation.cylinder(radius=0.04, height=0.082, sections=32)
    mesh.apply_transform(trimesh.transformations.rotation_matrix(math.pi / 2, [0, 1, 0]))  # axis along x
    mesh.apply_translation([0.0, 0.0, 0.04])  # touching the wall (z = 0), centred on x and y
    mug = GraspObject("mug_on_wall", 0.118, (80.0, 82.0), mesh)
    floor_x = float(mesh.bounds[1][0])
    bounds = BenchBounds().wall
    lo, hi = bounds.arrays()
    X = np.random.default_rng(3).uniform(lo, hi, size=(400, 5))
    blind = ScoopGraspModel(mug, carried_on_scoop=False, fingers_clear_on_slide=True)
    aware = ScoopGraspModel(mug, carried_on_scoop=False, fingers_clear_on_slide=True, floor_ahead=True)
    was, now = blind.evaluate(X)["feasible"], aware.evaluate(X)["feasible"]
    assert not (now & ~was).any() and (was & ~now).sum() > 20  # it only removes poses, many here

    def reach_x(model: ScoopGraspModel, x: np.ndarray) -> float:  # the hand's lowest point, object frame
        g = model.geometry
        tip_x = -g.scoop_length_m / 2 + g.finger_length_m  # the straight fingertips, in S
        pts = [[tip_x, s * g.finger_offset_m, g.palm_height_m] for s in (-1, 1)]
        pts += [[g.scoop_length_m / 2, s * g.scoop_width_m / 2, 0.0] for s in (-1, 1)]  # the tip's corners
        return float(model.to_object(x, np.array([pts]))[0, :, 0].max())

    for seed in range(3):
        plan = plan_scoop_grasp(mug, plane="wall", seed=seed, bounds=bounds)
        x = np.array([[plan.x[k] for k in VARIABLES]])
        assert plan.fitness > 0.0
        assert reach_x(aware, x) <= floor_x + aware.floor_tolerance_m + 1e-9, plan.x
        assert plan.x["d_m"] > 0.01  # the scoop's centre stands well above the mug's


@pytest.mark.parametrize("name", ["apple", "chips_can", "gelatin_box"])
def test_f_o2_gives_smaller_and_more_repeatable_d_than_f_o1(name: str) -> None:
    obj = load_object_set()[name]
    d = {o: [plan_scoop_grasp(obj, o, seed=s).x["d_m"] for s in range(5)] for o in ("f_o1", "f_o2")}
    assert np.mean(d["f_o2"]) < np.mean(d["f_o1"]), d
    assert np.std(d["f_o2"]) < np.std(d["f_o1"]), d


def test_plan_command_prints_the_plan_as_json() -> None:
    r = run_cli(
        "plan", "scoop-grasp", "--object", "apple", "--plane", "table", "--objective", "f_o2", "--json"
    )
    assert r.returncode == 0, r.stderr
    plan = json.loads(r.stdout)
    assert set(plan["x"]) == {"theta_r_rad", "theta_l_rad", "d_m", "gamma_rad", "alpha_rad"}
    assert plan["fitness"] == pytest.approx(plan["gii"] + plan["area_ratio"], abs=1e-5)
    r = run_cli("plan", "scoop-grasp", "--object", "unicorn")
    assert r.returncode == 2 and "unknown object 'unicorn'" in r.stderr


def test_a_can_taller_than_the_scoop_is_planned_down_a_wall_by_its_upper_part() -> None:
    """A standing 250 mm can against the wall, in the wall's frame (x down the wall, z out of
    it: the can lies along x): no pose lets it rest on the 101 mm scoop, but down a wall the
    table carries it and the fingers press it on the scoop — the plan takes its upper part,
    the palm passing above it (the object's centre more than 6 cm ahead of the scoop's)."""
    from scoopcell.planners.objects import GraspObject, rest_on_floor
    from scoopcell.planners.scoop_grasp.plan import plan_on_bench

    can = trimesh.creation.cylinder(radius=0.0375, height=0.25, sections=20)
    can.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    obj = GraspObject("can_on_wall", 0.2, (75, 250), rest_on_floor(can))
    assert plan_scoop_grasp(obj, "f_o2", "table").fitness == 0.0  # lifted on the scoop: it tips off
    plan = plan_on_bench(obj, "f_o2", "wall")
    assert plan.fitness > 0.0 and plan.x["d_m"] > 0.06
