"""The simulated SSG bench of thesis ch. 3: the Soft ScoopGripper on the iiwa, its four
motors, the wrist force loop with the hand's rotated TCP, and scene segmentation on the
rendered RGB-D cloud."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from scoopcell.app.config.objects import load_object_set
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.sim_cell.scoop_grasp.bench import SsgSimCell, build_ssg_sim_cell
from scoopcell.vision.point_cloud import crop_box, depth_to_points
from scoopcell.vision.scene_segmentation import choose_plane, segment_scene

CELL = Path(__file__).resolve().parents[2] / "config" / "cells" / "ssg_iiwa.yaml"


def hand_pose(p: list[float], x: list[float], z: list[float]) -> np.ndarray:
    """T_world_hand with the scoop's x and normal z given in the world."""
    xa, za = np.asarray(x, float), np.asarray(z, float)
    T = np.eye(4)
    T[:3, :3] = np.stack([xa, np.cross(za, xa), za], 1)
    T[:3, 3] = p
    return T


@pytest.fixture
def bench(tmp_path: Path) -> SsgSimCell:
    sim = build_ssg_sim_cell(load_ssg_cell(CELL), seed=3, cache_dir=tmp_path / "models")
    yield sim
    sim.close()


def test_the_hand_is_on_the_flange_and_its_motors_move(bench: SsgSimCell) -> None:
    T = bench.arm.tcp_pose()
    assert np.allclose(T, bench.kinematics.fk(bench.arm.joint_state().q_rad), atol=1e-6)
    s = bench.hand.set_dovetails(-0.6, 0.6)
    assert s.dovetail_rad == pytest.approx((-0.6, 0.6), abs=0.02)
    s = bench.hand.close_scoop(1.0)
    assert s.scoop_rad == pytest.approx(bench.world.cell.gripper.scoop_max_close_rad, abs=0.03)
    s = bench.hand.flex_fingers(1.0)
    assert min(s.flex_rad) > 1.5  # nothing in the way: both fingers curl fully
    s = bench.hand.extend_fingers()
    assert max(s.flex_rad) < 0.05
    with pytest.raises(Exception, match="outside"):
        bench.hand.set_dovetails(3.0, 0.0)


def test_a_force_move_with_the_rotated_hand_keeps_the_set_force_on_the_table(bench: SsgSimCell) -> None:
    # The SSG's TCP is turned against the flange (the sensor's frame); the force loop must
    # read the wrench in the flange's frame, or it presses the palm into the table.
    X, Z = [1.0, 0.0, 0.0], [0.0, 0.0, 1.0]
    bench.arm.move_to_pose(hand_pose([0.52, 0.0, 0.10], X, Z))
    r = bench.arm.guarded_move_linear(hand_pose([0.52, 0.0, -0.01], X, Z), 3.0, 0.02)
    assert r.status == "contact"
    bc, w = bench.world.bc, bench.world
    scoop_n: list[float] = []
    palm_n: list[float] = []

    def contacts() -> None:  # the table's push on the scoop and on the palm, while sliding
        if bench.ft.streaming and w.time_s > t_settled:
            cps = bc.getContactPoints(w.robot, w.table)
            scoop_n.append(sum(c[9] for c in cps if c[3] == w.idx.scoop_link))
            palm_n.append(sum(c[9] for c in cps if c[3] == w.idx.palm_link))

    t_settled = w.time_s + 0.5
    w.add_step_hook(contacts)
    r = bench.arm.force_move_linear(hand_pose([0.60, 0.0, 0.0], X, Z), np.array([0.0, 0.0, -1.0]), 4.0, 0.04)
    assert r.status == "done"
    assert r.T_world_tcp[0, 3] == pytest.approx(0.60, abs=0.005)
    assert len(scoop_n) > 100
    assert max(palm_n) == 0.0  # only the scoop touches the table
    assert 2.0 < float(np.mean(scoop_n)) < 8.0  # about the 4 N asked


def test_rendered_depth_gives_the_table_and_the_object_hull(bench: SsgSimCell) -> None:
    obj = load_object_set()["metal_mug"]  # Ø80 × 82 mm
    placed = bench.world.place_object(obj, (0.66, 0.0), 0.3)
    bench.world.advance(0.3)
    frame = bench.camera.read_rgbd()
    assert frame.depth_m.shape == (240, 320) and frame.depth_m.max() > 0.3
    pts = crop_box(
        depth_to_points(frame.depth_m, frame.intrinsics.matrix(), frame.T_world_camera),
        np.array([0.35, -0.3, -0.02]),
        np.array([0.86, 0.3, 0.2]),
    )
    scene = segment_scene(pts, seed=0, touch_m=0.012)  # the table's inliers take the lowest 4 mm
    table = scene.planes[choose_plane(scene, "table")[0]]
    assert abs(table.normal[2]) > 0.999 and abs(table.offset_m) < 0.003
    centre = bench.world.object_centre(placed)
    hull = scene.object_mesh
    assert np.linalg.norm(hull.centroid[:2] - centre[:2]) < 0.03  # one view sees the near side only
    top = hull.bounds[1][2] - table.offset_m
    assert top == pytest.approx(0.082, abs=0.006)
