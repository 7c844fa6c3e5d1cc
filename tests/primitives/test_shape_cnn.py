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
