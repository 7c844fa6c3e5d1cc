"""Scene segmentation on a synthetic point cloud with known answers: a table, a wall, and a
gelatin box against the wall; and the choice of the plane to slide on."""

from __future__ import annotations

import numpy as np
import pytest
import trimesh

from scoopcell.planners.objects import GraspObject
from scoopcell.planners.scoop_grasp.plan import plan_scoop_grasp
from scoopcell.vision.scene_segmentation import choose_plane, complete_on_planes, segment_scene

BOX_M = np.array([0.085, 0.028, 0.073])  # gelatin box, its 28 mm side against the wall


def _cloud(rng: np.random.Generator) -> np.ndarray:
    table = np.c_[rng.uniform(-0.2, 0.3, (6000, 2)), rng.normal(0, 0.001, 6000)]
    wall = np.c_[
        np.full(3000, 0.3) + rng.normal(0, 0.001, 3000),
        rng.uniform(-0.2, 0.3, 3000),
        rng.uniform(0, 0.3, 3000),
    ]
    box = trimesh.creation.box(BOX_M)
    box.apply_translation([0.3 - BOX_M[0] / 2, 0.05, BOX_M[2] / 2])
    surface = box.sample(2500, seed=1)
    keep = (surface[:, 2] > 0.002) & (surface[:, 0] < 0.298)  # the camera sees no hidden faces
    return np.vstack([table, wall, surface[keep] + rng.normal(0, 0.0005, (int(keep.sum()), 3))])


def test_planes_object_and_touch_are_found() -> None:
    scene = segment_scene(_cloud(np.random.default_rng(0)))
    kinds = sorted(p.kind for p in scene.planes[:2])
    assert kinds == ["table", "wall"]
    table = next(p for p in scene.planes if p.kind == "table")
    wall = next(p for p in scene.planes if p.kind == "wall")
    assert np.degrees(table.tilt_rad) < 2 and abs(table.offset_m) < 0.003 and table.normal[2] > 0
    assert np.degrees(wall.tilt_rad) > 88 and wall.normal[0] < 0  # out of the wall, into the room
    ext = scene.object_mesh.bounds[1] - scene.object_mesh.bounds[0]
    assert ext == pytest.approx(BOX_M, abs=0.006)
    assert {scene.planes[i].kind for i in scene.touched} == {"table", "wall"}


def test_plane_choice_by_config_and_automatically() -> None:
    scene = segment_scene(_cloud(np.random.default_rng(1)))
    i_table, _ = choose_plane(scene, "table")
    i_wall, _ = choose_plane(scene, "wall")
    assert scene.planes[i_table].kind == "table" and scene.planes[i_wall].kind == "wall"

    def score(mesh: trimesh.Trimesh) -> float:
        lo = mesh.bounds[0]
        rested = mesh.copy().apply_translation([0, 0, -lo[2]])
        return plan_scoop_grasp(GraspObject("seen", 0.1, (), rested), "f_o2", seed=0).fitness

    chosen, scores = choose_plane(scene, "auto", score)
    assert set(scores) == set(scene.touched) and chosen == max(scores, key=scores.get)
    assert all(s > 0 for s in scores.values())


def test_an_empty_scene_is_refused() -> None:
    rng = np.random.default_rng(2)
    table = np.c_[rng.uniform(-0.2, 0.3, (3000, 2)), np.zeros(3000)]
    with pytest.raises(ValueError, match="no object"):
        segment_scene(table)


def _bar_touching_the_wall(rng: np.random.Generator) -> tuple[np.ndarray, float]:
    """Table, wall (x = 0.3) and a 200 x 30 x 30 mm bar turned 45° that touches the wall with
    one end's corner only; what the camera sees of it (its top and its two faces toward the
    room). Returns the cloud and the bar's volume (m³)."""
    size = np.array([0.2, 0.03, 0.03])
    bar = trimesh.creation.box(size)
    bar.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 4, [0, 0, 1]))
    bar.apply_translation([0.3 - bar.bounds[1][0] - 0.001, 0.0, size[2] / 2])
    pts, faces = trimesh.sample.sample_surface(bar, 4000, seed=2)
    n = bar.face_normals[faces]
    seen = (n[:, 2] > 0.5) | ((np.abs(n[:, 2]) < 0.5) & (n[:, 0] < 0.0))  # top, and sides facing -x
    table = np.c_[rng.uniform(-0.2, 0.3, (6000, 2)), rng.normal(0, 0.001, 6000)]
    wall = np.c_[np.full(3000, 0.3), rng.uniform(-0.2, 0.3, 3000), rng.uniform(0, 0.3, 3000)]
    return np.vstack([table, wall, pts[seen]]), float(bar.volume)


def test_a_wall_completes_only_the_part_of_the_object_near_it() -> None:
    """The hidden side is filled toward the table from every point (the object stands on it),
    toward a wall only from the points near it: a bar touching the wall with one corner is not
    given a wedge of phantom volume from its whole outline to the wall; a box flush on the
    wall still gets its hidden back face."""
    cloud, volume = _bar_touching_the_wall(np.random.default_rng(1))
    scene = segment_scene(cloud)
    assert any(scene.planes[i].kind == "wall" for i in scene.touched)
    near = complete_on_planes(scene).object_mesh.volume
    whole = complete_on_planes(scene, wall_near_m=1.0).object_mesh.volume
    assert near < 1.5 * volume, (near, volume)
    assert whole > 2.0 * volume, (whole, volume)  # projecting all of it onto the wall: 2.6x
    flush = complete_on_planes(segment_scene(_cloud(np.random.default_rng(0))))
    assert flush.object_mesh.bounds[1][0] == pytest.approx(0.3, abs=0.003)  # reaches the wall
    ext = flush.object_mesh.bounds[1] - flush.object_mesh.bounds[0]
    assert ext == pytest.approx(BOX_M, abs=0.006)
