"""The scoop-selection CNN of thesis ch. 6.2.5 on disk: its dataset from a labelling campaign
(each trial's voxel grid of the object against the wall, labelled — as the thesis did — with
the measured success rate of every scoop on that object), its seeded training, and the
checkpoint it leaves: ``model.pt`` (weights), ``config.json`` (the scoops in output order, the
settings, the dataset), ``curve.json`` and ``curve.png`` (loss per epoch, train and held out).
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import asdict
from pathlib import Path
from typing import Any

import numpy as np
import torch

from scoopcell.app.runs.run_log import write_json_atomic
from scoopcell.app.runs.voxel_files import load_voxels
from scoopcell.planners.learning.train_settings import TrainSettings
from scoopcell.planners.learning.voxel_cnn import VoxelCnn, predict, train_voxel_cnn


class SelectionDataError(ValueError):
    """A labelling campaign that cannot train the CNN (missing, or no grids)."""


def labelled_grids(labels_dir: Path) -> tuple[np.ndarray, np.ndarray, list[str], list[str]]:
    """(grids (M, 32, 32, 32), targets (M, N), scoops, objects of each grid) from a
    ``kind: scoop_design`` campaign run with ``selection: every``: every grid of an object is
    labelled with each scoop's success rate on that object."""
    results = labels_dir / "results.json"
    if not results.exists():
        raise SelectionDataError(f"{results} is missing: run the labelling trials first")
    data = json.loads(results.read_text(encoding="utf-8"))
    trials = [t for t in data["trials"] if not t.get("error")]
    scoops = list(data["summary"]["scoops"])
    rate: dict[tuple[str, str], list[bool]] = {}
    for t in trials:
        rate.setdefault((t["object"], t["scoop"]), []).append(bool(t["success"]))
    grids, targets, objects = [], [], []
    for t in trials:
        path = t.get("voxels_path")
        if not path or not Path(path).exists():
            continue
        y = [float(np.mean(rate.get((t["object"], s), [False]))) for s in scoops]
        grids.append(load_voxels(Path(path)))
        targets.append(y)
        objects.append(t["object"])
    if not grids:
        raise SelectionDataError(f"{labels_dir}: no voxel grids recorded in its trials")
    return np.stack(grids), np.asarray(targets, dtype=np.float32), scoops, objects


def _scoop_params(labels_dir: Path) -> dict[str, list[float]]:
    data = json.loads((labels_dir / "results.json").read_text(encoding="utf-8"))
    return dict(data["summary"].get("scoop_params", {}))


def selection_scoop_params(model_dir: Path) -> dict[str, list[float]]:
    """x̂ (m, rad) of each scoop the CNN in ``model_dir`` chooses among, as it was trained."""
    return dict(json.loads((model_dir / "config.json").read_text(encoding="utf-8")).get("scoop_params", {}))


def _plot_curve(path: Path, train: list[float], val: list[float]) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(5, 3))
    ax.plot(train, label="train")
    if val:
        ax.plot(val, label="held out")
    ax.set_xlabel("epoch")
    ax.set_ylabel("binary cross-entropy")
    ax.legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def train_selection(labels_dir: Path, out_dir: Path, hand: str, settings: TrainSettings) -> dict[str, Any]:
    """Train on the campaign in ``labels_dir``; write the checkpoint into ``out_dir``; the
    summary (scoops, samples, final losses, time)."""
    import time

    grids, targets, scoops, objects = labelled_grids(labels_dir)
    t0 = time.perf_counter()
    result = train_voxel_cnn(grids, targets, loss="bce", settings=settings)
    out_dir.mkdir(parents=True, exist_ok=True)
    tmp = out_dir / "model.pt.tmp"
    torch.save(result.model.state_dict(), tmp)
    tmp.replace(out_dir / "model.pt")
    summary = {
        "hand": hand,
        "scoops": scoops,
        # x̂ of each scoop as the labels measured it (m, rad): what the CNN's choice mounts
        "scoop_params": _scoop_params(labels_dir),
        "samples": len(grids),
        "objects": sorted(set(objects)),
        "labels_dir": str(labels_dir),
        "settings": asdict(settings),
        "train_loss": round(result.train_loss[-1], 4),
        "val_loss": round(result.val_loss[-1], 4) if result.val_loss else None,
        "train_s": round(time.perf_counter() - t0, 1),
    }
    write_json_atomic(out_dir / "config.json", summary)
    write_json_atomic(out_dir / "curve.json", {"train_loss": result.train_loss, "val_loss": result.val_loss})
    _plot_curve(out_dir / "curve.png", result.train_loss, result.val_loss)
    return summary


def load_selection(model_dir: Path) -> tuple[VoxelCnn, list[str]]:
    """The trained CNN in ``model_dir`` and its scoops in output order."""
    cfg_path = model_dir / "config.json"
    if not cfg_path.exists() or not (model_dir / "model.pt").exists():
        raise SelectionDataError(f"{model_dir}: no trained selection CNN (run scoopcell design train-select)")
    cfg = json.loads(cfg_path.read_text(encoding="utf-8"))
    model = VoxelCnn(len(cfg["scoops"]))
    model.load_state_dict(torch.load(model_dir / "model.pt", weights_only=True))
    model.eval()
    return model, list(cfg["scoops"])


def choose_scoop(predicted: Mapping[str, float], plannable: Mapping[str, bool] | None = None) -> str:
    """The scoop to mount: the CNN's highest estimate among the scoops the scoop-grasp planner
    finds a feasible pre-grasp pose with (``plannable``; a scoop it does not list counts as
    plannable) — the CNN learnt rates, not geometry, and ranks a scoop whose plate cannot
    reach the object; the highest estimate overall where none is plannable."""
    if not predicted:
        raise ValueError("no scoops to choose from")
    ok = [s for s in predicted if (plannable or {}).get(s, True)]
    return max(ok or list(predicted), key=lambda s: predicted[s])


def predicted_success(model: VoxelCnn, scoops: list[str], grid: np.ndarray) -> dict[str, float]:
    """The CNN's success estimate of each scoop for one grid."""
    p = predict(model, grid[None])[0]
    return {s: round(float(v), 4) for s, v in zip(scoops, p, strict=True)}
