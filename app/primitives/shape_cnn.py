"""The shape model's classifier (thesis ch. 4.3.1): the voxel CNN of ``planners.learning``
(32³ grid; conv 32@5³, conv 32@3³, max-pool 2³, dense 128, dense 4) naming an object's shape —
sphere, cylinder, hollow, cuboid — from its partial cloud, trained on the training objects'
clouds from the cell's depth camera (the demonstrations'), augmented by stretches along the
object frame's axes (×0.6 to ×1.6 each: a dozen training objects, objects met of every
proportion), turns about the vertical and shifts.

The input: two grids centred on the object's box, their axes the object frame's (z up), one
holding the shape in its proportions and one filled by it (``shape_grid``): a departure from
the thesis's one grid — with one, a thin standing cylinder is a few voxels across and looks like
a box. torch is imported here only."""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.planners.primitives.object_model import SHAPES, ObjectFrame, Shape, object_frame
from scoopcell.vision.voxels import voxelise

GRID = 32
EDGE_SCALE = 1.15  # the grid's edge in box sizes
MODEL_FILE = "shape_cnn.pt"


def shape_grid(points_world_m: np.ndarray, frame: ObjectFrame, n: int = GRID) -> np.ndarray:
    """Two (n, n, n) occupancy grids of an object's points in its frame, stacked (2, n, n, n):
    the first's edge ``EDGE_SCALE`` × the box's largest size (the shape in its proportions),
    the second's axes each scaled by the box's size along it (a tall thin cylinder as many
    voxels across as a squat one, so its round section shows). Both are turned half a turn
    about z where needed so that the side the camera saw lies toward −x (a partial cloud's
    points crowd on that side of its box): one object, one input."""
    R = frame.T_world_object[:3, :3].copy()
    centre = R @ np.array([0.0, 0.0, frame.lwh_m[2] / 2]) + frame.T_world_object[:3, 3]
    if (np.asarray(points_world_m).mean(0) - centre) @ R[:, 0] > 0.0:
        R[:, :2] *= -1.0
    local = (np.asarray(points_world_m, dtype=float) - centre) @ R
    size = np.maximum(frame.lwh_m, 1e-3)
    whole = voxelise(local, np.zeros(3), np.eye(3), EDGE_SCALE * float(size.max()), n)
    filled = voxelise(local / size, np.zeros(3), np.eye(3), EDGE_SCALE, n)
    return np.stack([whole, filled])


SCALE_RANGE = (0.6, 1.6)  # each of the object frame's axes stretched by a factor in this range


def stretched(pts: np.ndarray, factors: np.ndarray) -> np.ndarray:
    """A cloud (world, m) stretched along its object frame's axes by ``factors`` (3,), about
    its box's bottom centre (it still stands on the table): a box stays a box of other
    proportions, a cylinder a cylinder (elliptic across), a cup a cup."""
    frame = object_frame(pts)
    T = frame.T_world_object
    local = (pts - T[:3, 3]) @ T[:3, :3]
    return np.asarray(local * factors @ T[:3, :3].T + T[:3, 3])


def augmented_grids(
    clouds: list[np.ndarray],
    labels: list[int],
    turns: int,
    rng: np.random.Generator,
    scale_range: tuple[float, float] = SCALE_RANGE,
) -> tuple[np.ndarray, np.ndarray]:
    """Each cloud ``turns`` times: stretched along its frame's axes by factors drawn
    log-uniformly from ``scale_range`` (``stretched``: the training objects are a dozen; the
    objects met are of every size and proportion), turned about the vertical through its
    centre by a random angle (the object frame found again: a turned partial cloud is what
    another yaw would show, roughly) and jittered by up to 3 mm, as grids with their labels."""
    grids, ys = [], []
    lo, hi = np.log(scale_range[0]), np.log(scale_range[1])
    for pts0, y in zip(clouds, labels, strict=True):
        for _ in range(turns):
            pts = stretched(pts0, np.exp(rng.uniform(lo, hi, 3))) if hi > lo else pts0
            c = pts.mean(0)
            R = Rotation.from_euler("z", rng.uniform(-math.pi, math.pi)).as_matrix()
            moved = (
                (pts - c) @ R.T
                + c
                + rng.normal(0.0, 0.001, pts.shape)
                + np.r_[rng.uniform(-0.003, 0.003, 2), 0.0]
            )
            grids.append(shape_grid(moved, object_frame(moved)))
            ys.append(y)
    return np.stack(grids), np.asarray(ys)


def train_shape_cnn(
    clouds: list[np.ndarray],
    shapes: list[str],
    out: Path,
    epochs: int = 25,
    turns: int = 4,
    seed: int = 0,
    scale_range: tuple[float, float] = SCALE_RANGE,
) -> dict[str, Any]:
    """Train the classifier on labelled clouds (world frame, m), save it in ``out`` with its
    settings and learning curve; the held-out accuracy (20 % of the clouds, never augmented
    into training)."""
    import torch

    from scoopcell.planners.learning.train_settings import TrainSettings
    from scoopcell.planners.learning.voxel_cnn import predict, train_voxel_cnn

    rng = np.random.default_rng(seed)
    labels = [SHAPES.index(s) for s in shapes]
    order = rng.permutation(len(clouds))
    n_val = max(1, round(0.2 * len(clouds)))
    val, train = order[:n_val], order[n_val:]
    Xtr, ytr = augmented_grids(
        [clouds[i] for i in train], [labels[i] for i in train], turns, rng, scale_range
    )
    Xva = np.stack([shape_grid(clouds[i], object_frame(clouds[i])) for i in val])
    yva = np.asarray([labels[i] for i in val])
    settings = TrainSettings(epochs=epochs, seed=seed, max_shift_voxels=1)
    result = train_voxel_cnn(Xtr, ytr, loss="ce", settings=settings, val_fraction=0.1)
    accuracy = float(np.mean(np.argmax(predict(result.model, Xva), 1) == yva))
    out.mkdir(parents=True, exist_ok=True)
    torch.save(result.model.state_dict(), out / MODEL_FILE)
    record = {
        "shapes": list(SHAPES),
        "grid": GRID,
        "edge_scale": EDGE_SCALE,
        "epochs": epochs,
        "turns": turns,
        "scale_range": list(scale_range),
        "seed": seed,
        "train_grids": len(Xtr),
        "held_out_clouds": len(val),
        "held_out_accuracy": accuracy,
        "train_loss": result.train_loss,
        "val_loss": result.val_loss,
    }
    (out / "shape_cnn.json").write_text(json.dumps(record) + "\n", encoding="utf-8")
    return record


class ShapeClassifier:
    """The trained classifier as the shape model's ``classify`` (points, frame) → shape."""

    def __init__(self, model_dir: Path) -> None:
        import torch

        from scoopcell.planners.learning.voxel_cnn import VoxelCnn

        path = model_dir / MODEL_FILE
        if not path.is_file():
            raise FileNotFoundError(f"{model_dir}: no {MODEL_FILE} (scoopcell primitives fit trains it)")
        self.model = VoxelCnn(len(SHAPES), GRID, in_channels=2)
        self.model.load_state_dict(torch.load(path, map_location="cpu", weights_only=True))
        self.model.eval()

    def __call__(self, points_world_m: np.ndarray, frame: ObjectFrame) -> Shape:
        """The shape the network scores highest."""
        from scoopcell.planners.learning.voxel_cnn import predict

        scores = predict(self.model, shape_grid(points_world_m, frame)[None])[0]
        return SHAPES[int(np.argmax(scores))]
