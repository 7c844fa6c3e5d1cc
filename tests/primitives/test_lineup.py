"""A slide on the table begins with the scoop's tip set down short of the object: a learned
path descends diagonally onto its pre-grasp (GMR smooths away the demonstrators' level run-in),
and followed as it is the scoop lands on the object and pushes it off or presses it down."""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from scoopcell.app.cli import primitives_bench
from scoopcell.app.primitives.demonstrator import SyntheticUser, UserStyle
from scoopcell.behaviors.primitives.lineup import along_m, lineup_pose
from scoopcell.planners.primitives.choice import GraspChoice
from scoopcell.planners.primitives.object_model import ObjectFrame
from tests.conftest import ROOT

L_M, HALF_W_M, CLEAR_M = 0.101, 0.045, 0.015


def _hand(x_m: float, y_m: float, yaw_rad: float, pitch_rad: float) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("ZY", [yaw_rad, pitch_rad]).as_matrix()
    T[:3, 3] = (x_m, y_m, 0.01)
    return T


def _box_cloud(centre_xy: tuple[float, float], size_m: tuple[float, float, float]) -> np.ndarray:
    g = np.stack(np.meshgrid(*(np.linspace(-s / 2, s / 2, 9) for s in size_m), indexing="ij"), -1)
    pts = g.reshape(-1, 3)
    pts[:, 2] += size_m[2] / 2
    pts[:, :2] += centre_xy
    return pts


def _tip(T: np.ndarray) -> np.ndarray:
    return T[:3, 3] + T[:3, :3] @ np.array([L_M / 2, 0.0, 0.0])


def test_the_tip_is_set_down_short_of_the_objects_near_side() -> None:
    T_pre = _hand(0.50, 0.0, 0.0, math.radians(11.0))  # tip at x ≈ 0.55, under a box from 0.52
    cloud = _box_cloud((0.56, 0.0), (0.08, 0.06, 0.05))
    L = lineup_pose(T_pre, cloud, L_M, HALF_W_M, CLEAR_M)
    assert L is not None
    assert np.allclose(L[:3, :3], T_pre[:3, :3]) and L[2, 3] == T_pre[2, 3]
    assert _tip(L)[0] == pytest.approx(0.52 - CLEAR_M, abs=1e-6)
    assert abs(L[1, 3]) < 1e-12  # moved along the heading only
    assert along_m(L, T_pre) == pytest.approx(-(_tip(T_pre)[0] - 0.52 + CLEAR_M))


def test_no_lineup_where_nothing_is_in_the_scoops_lane_or_the_tip_is_already_short() -> None:
    T_pre = _hand(0.50, 0.0, 0.0, math.radians(11.0))
    beside = _box_cloud((0.56, 0.20), (0.08, 0.06, 0.05))  # 20 cm to the side
    ahead = _box_cloud((0.64, 0.0), (0.04, 0.04, 0.05))  # near side 6 cm past the tip
    assert lineup_pose(T_pre, beside, L_M, HALF_W_M, CLEAR_M) is None
    assert lineup_pose(T_pre, ahead, L_M, HALF_W_M, CLEAR_M) is None


@settings(max_examples=60, deadline=None)
@given(
    yaw=st.floats(-math.pi, math.pi),
    pitch=st.floats(0.0, math.radians(45.0)),
    insert_m=st.floats(0.0, 0.08),
    lateral_m=st.floats(-0.03, 0.03),
)
def test_lined_up_the_tip_is_clear_of_every_point_in_its_lane(
    yaw: float, pitch: float, insert_m: float, lateral_m: float
) -> None:
    T_pre = _hand(0.5, 0.0, yaw, pitch)
    u = np.array([math.cos(yaw), math.sin(yaw)])
    v = np.array([-u[1], u[0]])
    tip = _tip(T_pre)[:2]
    pts = np.random.default_rng(0).uniform(-0.03, 0.03, (200, 3))
    pts[:, 2] += 0.03
    pts[:, :2] += tip + (0.03 - insert_m) * u + lateral_m * v  # the cloud's near edge insert_m behind the tip
    L = lineup_pose(T_pre, pts, L_M, HALF_W_M, CLEAR_M)
    rel = pts[:, :2] - _tip(T_pre if L is None else L)[:2]
    lane = np.abs(rel @ v) <= HALF_W_M
    assert (rel[lane] @ u).min() >= CLEAR_M - 1e-9
    if L is not None:  # and no farther back than that
        assert (rel[lane] @ u).min() == pytest.approx(CLEAR_M, abs=1e-9)


class _DescendingReach:
    """A synthetic user's pre-grasp reached by a straight diagonal descent from 8 cm back and
    6 cm up, the shape of a learned path's last leg (GMR's mean: the level run-in smoothed
    away)."""

    def __init__(self, user: SyntheticUser) -> None:
        self.user = user

    def choose(self, frame: ObjectFrame, points: np.ndarray, primitive_index: int | None) -> GraspChoice:
        c = self.user.choose(frame, points, primitive_index)
        T_pre = c.T_world_pregrasp
        u = np.r_[T_pre[:2, 0] / np.linalg.norm(T_pre[:2, 0]), 0.0]
        path = np.repeat(T_pre[None], 20, 0)
        for i, s in enumerate(np.linspace(1.0, 0.0, 20)):
            path[i, :3, 3] = T_pre[:3, 3] + s * (-0.08 * u + np.array([0.0, 0.0, 0.06]))
        return dataclasses.replace(c, path_world=path)


def _grasp_tape() -> primitives_bench.BenchGrasp:
    style = UserStyle("steady", 0.0, 0.0, 0.003, math.radians(1.0), 0.1, 0.09, 0.01)
    return primitives_bench.grasp_on_bench(
        ROOT / "config/cells/ssg_ur5_primitives.yaml",
        ROOT / "config/objects/primitives_test.yaml",
        "scotch_tape",
        primitives_bench.Placement(0.0, 0.0, 0.0),
        _DescendingReach(SyntheticUser(style, "B", 0.0, seed=2)),
        seed=2,
    )


def test_a_descending_path_slides_in_from_a_lineup_and_lands_on_the_object_without(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    lined = _grasp_tape()
    assert lined.report.outcome == "done" and lined.report.held_at_dropoff

    settings_for = primitives_bench.grasp_settings

    def no_lineup(*args: Any, **kwargs: Any) -> Any:  # the tip never short enough: no lineup
        return dataclasses.replace(settings_for(*args, **kwargs), lineup_clear_m=-1.0)

    monkeypatch.setattr(primitives_bench, "grasp_settings", no_lineup)
    landed = _grasp_tape()
    assert landed.report.held_at_dropoff is False
