"""The scoop design of thesis ch. 6: Eq. 6.1's scoop term, the quasi-static top grasp beside a
wall, the GA's optimum, and the Gaussian-mixture clustering with K by BIC."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from scoopcell.app.config.objects import load_object_set
from scoopcell.planners.grippers.scoop_part import ORIGINAL_SSG_SCOOP
from scoopcell.planners.grippers.soft_hand import SoftHandSpec
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
from scoopcell.planners.scoop_design.clustering import cluster_scoops
from scoopcell.planners.scoop_design.optimise import optimise_pair
from scoopcell.planners.scoop_design.top_grasp import TopScoopGraspModel, alignment_term


@pytest.fixture(scope="module")
def objects():
    return load_object_set("config/objects/ycb_like.yaml")


@given(
    wall=st.floats(0.0, 2 * math.pi),
    scoop=st.floats(-0.5, 0.5),
    turns=st.integers(-2, 2),
    off=st.floats(0.01, 3.0),
)
def test_scoop_term_is_one_when_the_scoop_is_parallel_to_the_wall(wall, scoop, turns, off) -> None:
    hand = wall - scoop + 2 * math.pi * turns
    assert alignment_term(np.array(hand), np.array(scoop), wall) == pytest.approx(1.0)
    assert alignment_term(np.array(hand + off), np.array(scoop), wall) < 1.0


def _x(params, hand_yaw: float) -> np.ndarray:
    return np.r_[params.vector(), hand_yaw][None]


def test_original_scoop_parallel_to_a_wall_grasps_an_apple(objects) -> None:
    wall = 0.7
    model = TopScoopGraspModel(objects["apple"], SoftScoopGripperSpec().top_grasp_hand(), wall_yaw_rad=wall)
    e = model.evaluate(_x(ORIGINAL_SSG_SCOOP, wall))
    assert bool(e["feasible"][0]) and bool(e["scoop_contact"][0])
    assert int(e["digit_contacts"][0]) == 2
    assert e["gii"][0] > 0.3
    assert e["alignment"][0] == pytest.approx(1.0)
    # turned a quarter turn, the plate's end is at the wall and its face cuts into the apple
    crossed = model.evaluate(_x(ORIGINAL_SSG_SCOOP, wall + math.pi / 2))
    assert not bool(crossed["feasible"][0]) and crossed["fitness"][0] == 0.0


def test_a_scoop_inside_the_palm_puts_the_palm_through_the_wall(objects) -> None:
    model = TopScoopGraspModel(objects["mug"], SoftHandSpec().top_grasp_hand(), wall_yaw_rad=2.0)
    inside = np.array([[0.02, 0.0, 0.07, 0.06, 0.0, 2.0]])  # δx 20 mm: the palm reaches to 50 mm
    assert not bool(model.evaluate(inside)["feasible"][0])
    beyond = np.array([[0.065, 0.0, 0.07, 0.06, 0.0, 2.0]])
    assert bool(model.evaluate(beyond)["feasible"][0])


@pytest.mark.parametrize("name", ["apple", "cracker_box", "mug"])
def test_the_ga_finds_a_scoop_at_least_as_good_as_the_original(objects, name) -> None:
    hand = SoftScoopGripperSpec().top_grasp_hand()
    wall = 1.3
    best = optimise_pair(objects[name], hand, wall, seed=3)
    original = TopScoopGraspModel(objects[name], hand, wall_yaw_rad=wall).evaluate(
        _x(ORIGINAL_SSG_SCOOP, wall)
    )
    assert best.fitness >= float(original["fitness"][0]) - 1e-9
    assert best.alignment > 0.9  # the scoop ends up (nearly) parallel to the wall
    assert best.scoop_contact


@settings(max_examples=6, deadline=None)
@given(seed=st.integers(0, 10_000))
def test_gmm_recovers_well_separated_scoops_with_k_by_bic(seed: int) -> None:
    rng = np.random.default_rng(seed)
    centres = np.array(
        [[0.05, 0.00, 0.06, 0.05, -0.1], [0.07, -0.02, 0.11, 0.08, 0.25], [0.09, 0.02, 0.09, 0.06, -0.4]]
    )
    spread = np.array([0.002, 0.002, 0.003, 0.002, 0.02])
    X = np.vstack([c + spread * rng.normal(size=(60, 5)) for c in centres])
    clusters = cluster_scoops(X, seed=seed)
    assert clusters.k == 3
    for c in centres:  # every true scoop has a mean within a few spreads of it
        assert np.min(np.max(np.abs(clusters.means - c) / spread, axis=1)) < 3.0
    assert sorted(np.bincount(clusters.labels).tolist()) == [60, 60, 60]
    one = cluster_scoops(centres[0] + spread * rng.normal(size=(120, 5)), seed=seed)
    assert one.k == 1
