"""The learning parts of the primitives system (thesis ch. 4): GMR, BIC, K-means by silhouette,
DTW alignment, the object frame, and the primitives fitted on demonstrations of known
structure."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from scoopcell.planners.mixtures import fit_mixture_bic, kmeans_by_silhouette, regress
from scoopcell.planners.primitives.object_model import object_frame, shape_properties
from scoopcell.planners.primitives.pregrasp import hand_pose, pose_vector, strategy_of
from scoopcell.planners.primitives.primitive_model import fit_box_classes, fit_class_primitives
from scoopcell.planners.primitives.trajectories import (
    align_all,
    align_to,
    c_to_pose,
    fit_trajectory_model,
    pose_to_c,
)


def test_gmr_recovers_the_conditional_mean_of_a_linear_gaussian_model() -> None:
    """y = A x + b + noise: a mixture fitted to samples of (x, y) regresses y on x to A x + b."""
    rng = np.random.default_rng(4)
    A = np.array([[0.8, -0.3], [0.2, 0.5], [-0.6, 0.1]])
    b = np.array([0.05, -0.02, 0.1])
    x = rng.normal(0.0, 0.1, size=(2000, 2))
    y = x @ A.T + b + rng.normal(0.0, 0.005, size=(2000, 3))
    fit = fit_mixture_bic(np.hstack([x, y]), (1, 2, 3), seed=0)
    queries = rng.normal(0.0, 0.08, size=(50, 2))
    predicted = regress(fit, np.array([0, 1]), queries)
    assert np.abs(predicted - (queries @ A.T + b)).max() < 0.01


@pytest.mark.parametrize("true_k", [1, 3, 5])
def test_bic_picks_the_true_number_of_components(true_k: int) -> None:
    rng = np.random.default_rng(true_k)
    centres = rng.uniform(-10.0, 10.0, size=(true_k, 3))
    while (
        true_k > 1
        and min(np.linalg.norm(a - b) for i, a in enumerate(centres) for b in centres[i + 1 :]) < 6.0
    ):
        centres = rng.uniform(-10.0, 10.0, size=(true_k, 3))
    X = np.vstack([c + rng.normal(0.0, 0.7, size=(150, 3)) for c in centres])
    assert fit_mixture_bic(X, seed=1).k == true_k


def test_silhouette_picks_the_number_of_separated_clusters() -> None:
    rng = np.random.default_rng(2)
    centres = np.array([[0.0, 0.0], [5.0, 0.0], [0.0, 5.0], [5.0, 5.0]])
    X = np.vstack([c + rng.normal(0.0, 0.4, size=(40, 2)) for c in centres])
    result = kmeans_by_silhouette(X, (2, 3, 4, 5, 6), seed=0)
    assert result.n == 4
    assert {len(set(result.labels[i * 40 : (i + 1) * 40].tolist())) for i in range(4)} == {1}


@settings(max_examples=25, deadline=None)
@given(st.floats(0.4, 2.5), st.integers(40, 90))
def test_dtw_aligns_a_time_warped_copy_of_a_trajectory(power: float, n: int) -> None:
    """A path sampled at warped times t**power is put back on the reference's time base."""

    def path(t: np.ndarray) -> np.ndarray:
        return np.stack([np.sin(2.5 * t), t**2, np.cos(1.7 * t) * 0.3], 1)

    t_ref = np.linspace(0.0, 1.0, 60)
    warped = path(np.linspace(0.0, 1.0, n) ** power)
    aligned_error = np.abs(align_to(path(t_ref), warped) - path(t_ref)).mean()
    assert aligned_error < 0.02
    unaligned_error = np.abs(path(t_ref**power) - path(t_ref)).mean()  # resampled by index alone
    if unaligned_error > 0.05:
        assert aligned_error < 0.25 * unaligned_error


def test_trajectory_model_reproduces_the_demonstrated_approach() -> None:
    """Demonstrations of one approach at different speeds: GMR over t reproduces it and ends at
    the pre-grasp."""
    rng = np.random.default_rng(0)
    start = np.array([-0.25, 0.0, 0.2, 0.0, 0.3, 0.0])
    paths = []
    for _ in range(12):
        n = int(rng.integers(40, 80))
        s = np.linspace(0.0, 1.0, n) ** rng.uniform(0.7, 1.4)
        blend = 10 * s**3 - 15 * s**4 + 6 * s**5  # minimum jerk
        paths.append((1.0 - blend)[:, None] * (start + rng.normal(0, 0.005, 6))[None])
    model = fit_trajectory_model("B", paths, seed=0)
    c = model.path(15)
    assert np.allclose(c[-1], 0.0)
    # GMR's linear components bias the ends a little (here 2.5 cm of a 25 cm approach); along
    # the path it follows the minimum-jerk profile the demonstrations share
    assert np.abs(c[0] - start).max() < 0.04
    mean_demo = align_all(paths).mean(0)
    on_15 = mean_demo[np.round(np.linspace(0, len(mean_demo) - 1, 15)).astype(int)]
    assert np.abs(c - on_15).mean() < 0.01
    assert np.all(np.diff(c[:, 0]) > -0.005)  # moves in toward the object all the way
    T = model.world_path(c_to_pose(np.array([0.5, 0.1, 0.05, 0.0, 0.0, 0.2])), 10)
    assert np.allclose(T[-1][:3, 3], [0.5, 0.1, 0.05], atol=1e-9)


def test_pose_vector_round_trip_and_strategies() -> None:
    for p in (
        np.array([-0.08, 0.01, 0.005, 0.1, 0.0, math.radians(10), 0.0, 0.0]),
        np.array([-0.06, 0.0, 0.06, 1.5, 0.05, math.radians(45), 0.3, -0.3]),
        np.array([-0.07, 0.0, 0.09, -0.2, math.radians(85), 0.05, 0.0, 0.0]),
    ):
        T, gamma = hand_pose(p)
        assert np.allclose(pose_vector(T, gamma), p, atol=1e-9)
        assert np.allclose(pose_to_c(c_to_pose(pose_to_c(T))), pose_to_c(T))
    assert [
        strategy_of(p)
        for p in (
            np.array([0, 0, 0, 0, 0, math.radians(10), 0, 0]),
            np.array([0, 0, 0, 0, 0, math.radians(45), 0, 0]),
            np.array([0, 0, 0, 0, math.radians(80), 0, 0, 0]),
        )
    ] == ["B", "A", "C"]


@settings(max_examples=40, deadline=None)
@given(
    st.floats(0.02, 0.15),
    st.floats(0.02, 0.25),
    st.floats(0.02, 0.2),
    st.floats(-math.pi, math.pi),
    st.floats(0.3, 0.7),
    st.floats(-0.3, 0.3),
)
def test_object_frame_of_a_box_cloud(a: float, b: float, h: float, yaw: float, x: float, y: float) -> None:
    """The frame of a box's surface points: y along its longest side, x away from the base,
    the sizes [l, w, h] with w ≥ l."""
    rng = np.random.default_rng(0)
    local = rng.uniform(-0.5, 0.5, size=(400, 3)) * [a, b, h] + [0, 0, h / 2]
    c, s = math.cos(yaw), math.sin(yaw)
    world = local @ np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]]).T + [x, y, 0]
    frame = object_frame(world)
    assert np.allclose(sorted(frame.lwh_m[:2]), sorted([a, b]), atol=0.01 * max(a, b) + 2e-3)
    assert frame.lwh_m[1] >= frame.lwh_m[0]
    assert abs(frame.lwh_m[2] - h) < 0.01 * h + 1e-3
    T = frame.T_world_object
    assert T[:3, 0] @ np.array([x, y, 0]) > 0  # x points away from the base at the origin
    assert np.allclose(np.cross(T[:3, 1], T[:3, 2]), T[:3, 0])
    assert list(shape_properties("sphere", frame.lwh_m)) == [frame.lwh_m[2]]


def _demos(rng: np.random.Generator, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Pre-grasps of two strategies whose height follows the object's: B at the bottom, flat;
    A at 80 % of the height, inclined 45°."""
    h_obj = rng.uniform(0.04, 0.12, n)
    top = rng.random(n) < 0.5
    p = np.zeros((n, 8))
    p[:, 0] = -0.06 - 0.5 * h_obj * top + rng.normal(0, 0.003, n)
    p[:, 2] = np.where(top, 0.8 * h_obj, 0.005) + rng.normal(0, 0.002, n)
    p[:, 5] = np.where(top, math.radians(45), math.radians(10)) + rng.normal(0, 0.03, n)
    return p, h_obj[:, None]


def test_primitives_found_and_regressed_from_structured_demonstrations() -> None:
    rng = np.random.default_rng(7)
    p, d = _demos(rng, 120)
    prims = fit_class_primitives("sphere", p, d, seed=0)
    assert [q.strategy for q in prims] == ["A", "B"]
    top, bottom = prims
    for h_obj in (0.05, 0.1):
        assert abs(top.pregrasp(np.array([h_obj]))[2] - 0.8 * h_obj) < 0.008
        assert abs(bottom.pregrasp(np.array([h_obj]))[2] - 0.005) < 0.004
    with pytest.raises(ValueError, match="length 1"):
        top.pregrasp(np.array([0.1, 0.2]))


def test_box_classes_by_bic() -> None:
    rng = np.random.default_rng(3)
    boxes = np.vstack(
        [
            np.array(c) + rng.normal(0, 0.004, size=(30, 3))
            for c in ([0.03, 0.04, 0.03], [0.06, 0.07, 0.22], [0.12, 0.16, 0.06])
        ]
    )
    classes = fit_box_classes(boxes, seed=0)
    assert classes.mixture.k == 3
    assert classes.classify(np.array([0.03, 0.04, 0.035])) == "1"
    assert classes.classify(np.array([0.06, 0.07, 0.2])) == "2"  # classes numbered by volume
    assert classes.classify(np.array([0.11, 0.15, 0.06])) == "3"
    assert len(set(classes.labels()[:30])) == 1


@settings(max_examples=40, deadline=None)
@given(
    st.floats(0.015, 0.07),
    st.floats(0.03, 0.25),
    st.floats(-math.pi, math.pi),
    st.floats(0.3, 0.7),
    st.floats(-0.3, 0.3),
    st.booleans(),
)
def test_a_round_objects_frame_points_away_from_the_base_however_the_cloud_lies(
    r: float, h: float, spin: float, x: float, y: float, half_seen: bool
) -> None:
    """A can's footprint has no longest side (the rectangle OpenCV fits a disc lies at any
    angle): its x points from the base to its centre whatever the cloud's own turn, seen
    whole or only its near half, so a grasp demonstrated beside one can is put beside the next."""
    rng = np.random.default_rng(1)
    a = rng.uniform(-math.pi / 2 if half_seen else -math.pi, math.pi / 2 if half_seen else math.pi, 600)
    a += math.atan2(-y, -x) + spin * (not half_seen)  # the near half faces the base
    z = rng.uniform(0.0, h, 600)
    world = np.c_[x + r * np.cos(a), y + r * np.sin(a), z]
    frame = object_frame(world)
    T = frame.T_world_object
    away = (T[:2, 3]) / np.linalg.norm(T[:2, 3])
    assert T[:2, 0] @ away > math.cos(math.radians(1.0))
    assert np.allclose(np.cross(T[:3, 1], T[:3, 2]), T[:3, 0])


@settings(max_examples=40, deadline=None)
@given(st.floats(0.02, 0.12), st.floats(-math.pi, math.pi), st.floats(0.3, 0.7), st.floats(-0.3, 0.3))
def test_a_square_objects_frame_keeps_its_sides_and_faces_the_base(
    s: float, yaw: float, x: float, y: float
) -> None:
    """A cube's x is the one of its four side directions nearest to pointing away from the base
    (drawn where one is nearer by more than 4°: at a tie either is right, and the cloud's
    rectangle lies within a degree or so of the cube's own)."""
    rng = np.random.default_rng(2)
    local = rng.uniform(-0.5, 0.5, size=(400, 3)) * [s, s, s] + [0, 0, s / 2]
    c, si = math.cos(yaw), math.sin(yaw)
    world = local @ np.array([[c, -si, 0], [si, c, 0], [0, 0, 1]]).T + [x, y, 0]
    T = object_frame(world).T_world_object
    sides = [np.array([math.cos(yaw + k * math.pi / 2), math.sin(yaw + k * math.pi / 2)]) for k in range(4)]
    away = np.array([x, y]) / math.hypot(x, y)
    off_deg = sorted(math.degrees(math.acos(float(np.clip(d @ away, -1.0, 1.0)))) for d in sides)
    assume(off_deg[1] - off_deg[0] > 4.0)
    best = max(sides, key=lambda d: float(d @ away))
    assert T[:2, 0] @ best > math.cos(math.radians(2.0))


def test_a_demonstration_from_the_opposite_side_does_not_turn_a_side_grasp_primitive() -> None:
    """Eleven strategy-C grasps beside a can approached along +y (φ = 90°, the hand 3.5 cm to
    −x) and one along −y: the primitive stays beside the can as the eleven were, facing +y —
    averaged in, the one would pull the hand toward the can's axis and turn it."""
    rng = np.random.default_rng(3)
    n = 12
    phi = np.r_[np.full(n - 1, math.pi / 2), -math.pi / 2] + rng.normal(0.0, 0.02, n)
    p = np.zeros((n, 8))
    p[:, 0] = -0.035 * np.sin(phi) + rng.normal(0.0, 0.002, n)  # beside the can, on its near side
    p[:, 2] = 0.115 + rng.normal(0.0, 0.002, n)
    p[:, 3], p[:, 4] = phi, math.radians(90.0) + rng.normal(0.0, 0.02, n)
    d = np.c_[rng.uniform(0.04, 0.07, n), rng.uniform(0.2, 0.23, n)]
    prims = fit_class_primitives("cylinder", p, d, seed=0)
    assert prims and all(q.strategy == "C" for q in prims)
    assert sum(q.n_demos for q in prims) == n - 1
    for prim in prims:
        q = prim.pregrasp(np.array([0.05, 0.21]))
        assert q[3] == pytest.approx(math.pi / 2, abs=0.05)
        assert q[0] == pytest.approx(-0.035, abs=0.005)
