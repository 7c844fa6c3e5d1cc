"""The scoop-selection CNN (thesis ch. 6.2.5): voxel grids of a scene, the VoxNet-like network
trained seeded on labelled grids, its checkpoint read back to predict."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from scoopcell.app.runs.voxel_files import load_voxels, save_voxels
from scoopcell.app.scoop_design.selection import (
    SelectionDataError,
    labelled_grids,
    load_selection,
    predicted_success,
    train_selection,
)
from scoopcell.planners.learning.train_settings import TrainSettings
from scoopcell.planners.learning.voxel_cnn import predict, train_voxel_cnn
from scoopcell.vision.voxels import voxelise, wall_frame


def test_voxelise_bins_points_in_the_wall_frame() -> None:
    R = wall_frame(np.array([0.0, -1.0, 0.3]))  # a wall whose normal points along −y
    assert pytest.approx(np.eye(3)) == R.T @ R
    assert R[:, 0] == pytest.approx([0.0, -1.0, 0.0]) and R[:, 2] == pytest.approx([0.0, 0.0, 1.0])
    centre = np.array([0.5, 0.2, 0.1])
    # one point 0.1 m in front of the centre (along the normal), one outside the 0.3 m grid
    pts = centre + np.array([[0.0, -0.1, 0.0], [0.0, 0.0, 0.2]])
    grid = voxelise(pts, centre, R, edge_m=0.3, n=30)
    assert grid.sum() == 1.0
    assert tuple(np.argwhere(grid)[0]) == (25, 15, 15)


def _blobs(n: int, rng: np.random.Generator) -> tuple[np.ndarray, np.ndarray]:
    """Low wide slabs (scoop 0 works) and tall thin posts (scoop 1 works), jittered."""
    G = np.zeros((n, 32, 32, 32), np.float32)
    Y = np.zeros((n, 2), np.float32)
    for i in range(n):
        dx, dy = rng.integers(-3, 4, 2)
        if i % 2 == 0:
            G[i, 10 + dx : 22 + dx, 10 + dy : 22 + dy, 2:6] = 1
            Y[i] = [0.9, 0.1]
        else:
            G[i, 14 + dx : 18 + dx, 14 + dy : 18 + dy, 2:26] = 1
            Y[i] = [0.2, 0.8]
    return G, Y


def test_voxel_cnn_learns_which_scoop_suits_which_shape_seeded() -> None:
    rng = np.random.default_rng(0)
    G, Y = _blobs(24, rng)
    s = TrainSettings(epochs=6, seed=3)
    a = train_voxel_cnn(G, Y, settings=s)
    b = train_voxel_cnn(G, Y, settings=s)
    assert a.train_loss == pytest.approx(b.train_loss)  # seeded: the same curve
    assert a.train_loss[-1] < a.train_loss[0]
    new, _ = _blobs(6, np.random.default_rng(1))
    p = predict(a.model, new)
    assert np.all(p[0::2, 0] > p[0::2, 1]) and np.all(p[1::2, 1] > p[1::2, 0])


def test_selection_is_trained_on_a_campaign_and_read_back(tmp_path: Path) -> None:
    G, _ = _blobs(12, np.random.default_rng(2))
    trials = []
    for i, g in enumerate(G):
        obj = "slab" if i % 2 == 0 else "post"
        for scoop in ("OS", "1A"):
            path = tmp_path / "voxels" / f"{i}_{scoop}.npy"
            save_voxels(path, g)
            ok = (scoop == "OS") == (obj == "slab") or i % 6 == 1
            trials.append(
                {"object": obj, "scoop": scoop, "success": ok, "voxels_path": str(path), "error": None}
            )
    labels = tmp_path / "labels"
    labels.mkdir()
    (labels / "results.json").write_text(json.dumps({"summary": {"scoops": ["OS", "1A"]}, "trials": trials}))
    grids, targets, scoops, objects = labelled_grids(labels)
    assert scoops == ["OS", "1A"] and grids.shape == (24, 32, 32, 32)
    assert load_voxels(Path(trials[0]["voxels_path"])) == pytest.approx(G[0])
    slab = targets[[o == "slab" for o in objects]]
    assert slab[:, 0] == pytest.approx(1.0) and slab[:, 1] == pytest.approx(
        0.0
    )  # every grid: the object's rates
    out = tmp_path / "select"
    summary = train_selection(labels, out, "ssg", TrainSettings(epochs=8, seed=0))
    assert summary["samples"] == 24 and (out / "curve.png").exists()
    assert len(json.loads((out / "curve.json").read_text())["train_loss"]) == 8
    model, names = load_selection(out)
    assert names == ["OS", "1A"]
    assert predicted_success(model, names, G[0])["OS"] > predicted_success(model, names, G[0])["1A"]
    with pytest.raises(SelectionDataError, match="no trained selection CNN"):
        load_selection(tmp_path / "nothing")
    with pytest.raises(SelectionDataError, match=r"results\.json is missing"):
        labelled_grids(tmp_path / "nothing")
