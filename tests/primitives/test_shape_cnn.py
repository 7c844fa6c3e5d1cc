"""The shape model's voxel CNN (thesis ch. 4.3.1) names the shape of objects it never saw:
random spheres, cylinders (standing and lying), hollows (cups, rings, open boxes) and cuboids,
seen by the cell's depth camera, held aside from training."""

from __future__ import annotations

from pathlib import Path

import pytest

from scoopcell.planners.primitives.object_model import SHAPES, object_frame
from tests.primitives.shape_scenes import clouds


@pytest.fixture(scope="module")
def scenes(tmp_path_factory: pytest.TempPathFactory) -> tuple[dict[str, list], dict[str, list]]:
    tmp = tmp_path_factory.mktemp("shapes")
    train = {s: clouds(s, 50, 10 + i, tmp) for i, s in enumerate(SHAPES)}
    held_aside = {s: clouds(s, 15, 50 + i, tmp) for i, s in enumerate(SHAPES)}
    return train, held_aside


def test_the_cnn_names_held_aside_shapes(
    scenes: tuple[dict[str, list], dict[str, list]], tmp_path: Path
) -> None:
    from scoopcell.app.primitives.shape_cnn import ShapeClassifier, train_shape_cnn

    train, held_aside = scenes
    record = train_shape_cnn(
        [c for s in SHAPES for c in train[s]],
        [s for s in SHAPES for _ in train[s]],
        tmp_path,
        epochs=15,
        turns=3,
    )
    assert record["train_loss"][-1] < record["train_loss"][0]
    classify = ShapeClassifier(tmp_path)
    right = sum(classify(c, object_frame(c)) == s for s in SHAPES for c in held_aside[s])
    assert right >= 0.95 * sum(len(v) for v in held_aside.values())


def test_a_stretched_cloud_keeps_its_shape_in_other_proportions() -> None:
    """The training augmentation: a box's cloud stretched along its own frame's axes is a box
    whose sides are stretched by those factors, still standing on the table where it stood."""
    import numpy as np

    from scoopcell.app.primitives.shape_cnn import stretched

    rng = np.random.default_rng(4)
    yaw = 0.6
    R = np.array([[np.cos(yaw), -np.sin(yaw), 0.0], [np.sin(yaw), np.cos(yaw), 0.0], [0.0, 0.0, 1.0]])
    local = rng.uniform([-0.02, -0.05, 0.0], [0.02, 0.05, 0.07], (400, 3))  # 4 × 10 × 7 cm
    cloud = local @ R.T + [0.55, 0.05, 0.0]
    before = object_frame(cloud)
    after = object_frame(stretched(cloud, np.array([1.5, 0.7, 1.2])))
    np.testing.assert_allclose(after.lwh_m, before.lwh_m * [1.5, 0.7, 1.2], rtol=0.03)
    np.testing.assert_allclose(after.T_world_object[:3, 3], before.T_world_object[:3, 3], atol=2e-3)
