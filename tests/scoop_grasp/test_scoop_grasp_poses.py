"""Where the hand goes for a planned scoop grasp: the plane frame, the object in it, and the
slide's poses put the object at S(d, 0), turned by γ, with the scoop's tip clear of it at the
start."""

from __future__ import annotations

import math

import numpy as np
import pytest
import trimesh

from scoopcell.planners.grippers.ssg import SoftScoopGripperGeometry
from scoopcell.planners.scoop_grasp.poses import grasp_poses, object_in_plane, sliding_frame


def box_on_table(centre_xy: tuple[float, float], yaw: float) -> trimesh.Trimesh:
    m = trimesh.creation.box([0.04, 0.10, 0.06])
    m.apply_translation([0, 0, 0.03])
    m.apply_transform(trimesh.transformations.rotation_matrix(yaw, [0, 0, 1]))
    m.apply_translation([*centre_xy, 0.0])
    return m


def test_table_frame_points_away_from_the_base_and_the_object_rests_in_it() -> None:
    hull = box_on_table((0.6, 0.2), 0.3)
    T = sliding_frame(np.array([0, 0, 1.0]), 0.0, hull, np.array([0.6, 0.2, 0.0]))
    assert np.allclose(T[:3, 2], [0, 0, 1])
    assert np.allclose(T[:3, 0], np.array([0.6, 0.2, 0]) / np.linalg.norm([0.6, 0.2]))
    assert np.allclose(T[:3, 3], [0.6, 0.2, 0.0], atol=1e-9)
    obj = object_in_plane("box", hull, T)
    lo, hi = obj.mesh.bounds
    assert lo[2] == pytest.approx(0.0, abs=1e-9) and hi[2] == pytest.approx(0.06)
    assert (lo[0] + hi[0]) / 2 == pytest.approx(0.0, abs=1e-9)


@pytest.mark.parametrize("gamma", [-0.8, 0.0, 0.5])
def test_the_slide_ends_with_the_object_at_s_d_and_starts_clear_of_it(gamma: float) -> None:
    g = SoftScoopGripperGeometry()
    hull = box_on_table((0.6, 0.0), 0.0)
    T_wp = sliding_frame(np.array([0, 0, 1.0]), 0.0, hull, np.array([1.0, 0, 0]))
    obj = object_in_plane("box", hull, T_wp)
    x = {"theta_r_rad": 0.0, "theta_l_rad": 0.0, "d_m": 0.02, "gamma_rad": gamma, "alpha_rad": 0.1}
    p = grasp_poses(
        x, obj, T_wp, g, attack_rad=0.0, clearance_m=0.02, overtravel_m=0.0, approach_height_m=0.05
    )
    # At the end the object's centre is d along the scoop's x from the hand's origin.
    end = p.T_slide_end
    along = end[:3, :3].T @ (np.array([0.6, 0.0, end[2, 3]]) - end[:3, 3])
    assert along[0] == pytest.approx(0.02, abs=1e-6) and along[1] == pytest.approx(0.0, abs=1e-6)
    # The scoop's x axis points at -γ in the plane frame (here the world's x).
    assert math.atan2(end[1, 0], end[0, 0]) == pytest.approx(-gamma, abs=1e-6)
    # Rolled by α about that axis at the end, not at the start.
    assert np.allclose(p.T_slide_start[:3, 2], [0, 0, 1], atol=1e-9)
    assert math.acos(np.clip(end[:3, 2] @ [0, 0, 1], -1, 1)) == pytest.approx(0.1, abs=1e-6)
    # At the start the tip is 2 cm before every point of the object along the slide.
    u = end[:3, 0]
    tip = p.T_slide_start[:3, 3] + u * g.scoop_length_m / 2
    assert np.min((hull.vertices - tip) @ u) == pytest.approx(0.02, abs=1e-6)
    assert p.slide_m == pytest.approx(np.linalg.norm(end[:3, 3] - p.T_slide_start[:3, 3]), abs=1e-6)
    assert p.T_approach[2, 3] == pytest.approx(0.05)  # above the plane, then a guarded move down


def test_a_wall_frame_slides_down_the_wall() -> None:
    m = trimesh.creation.box([0.06, 0.08, 0.08])
    m.apply_translation([0.70, 0.0, 0.04])  # its far face on the wall at x = 0.73
    T = sliding_frame(np.array([-1.0, 0, 0]), -0.73, m, np.array([0, 0, -1.0]))
    assert np.allclose(T[:3, 2], [-1, 0, 0]) and np.allclose(T[:3, 0], [0, 0, -1])
    assert T[0, 3] == pytest.approx(0.73)
    obj = object_in_plane("box", m, T)
    assert obj.mesh.bounds[1][2] == pytest.approx(0.06)  # its depth off the wall


def test_the_overtravel_stops_short_of_a_wall_ahead() -> None:
    """A box 1 cm from a wall (face at x = 0.65, normal −x): the 8 cm overtravel would drive
    the tip into the wall; the slide ends with the tip 5 mm short of it instead."""
    g = SoftScoopGripperGeometry()
    hull = box_on_table((0.62, 0.0), 0.0)  # its far face at x = 0.64
    T_wp = sliding_frame(np.array([0, 0, 1.0]), 0.0, hull, np.array([1.0, 0, 0]))
    obj = object_in_plane("box", hull, T_wp)
    x = {"theta_r_rad": 0.0, "theta_l_rad": 0.0, "d_m": 0.0, "gamma_rad": 0.0, "alpha_rad": 0.0}
    kw = dict(attack_rad=0.1, clearance_m=0.02, overtravel_m=0.08, approach_height_m=0.05)
    free = grasp_poses(x, obj, T_wp, g, **kw)
    walled = grasp_poses(x, obj, T_wp, g, **kw, stop_planes=((np.array([-1.0, 0, 0]), -0.65),))

    def tip_x(T: np.ndarray) -> float:
        return float((T @ np.r_[g.scoop_length_m / 2, 0.0, 0.0, 1.0])[0])

    assert tip_x(free.T_slide_end) > 0.65  # without the wall: through it
    assert tip_x(walled.T_slide_end) == pytest.approx(0.645, abs=1e-6)
    assert walled.slide_m < free.slide_m
