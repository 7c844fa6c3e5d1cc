"""``scoopcell primitives fit``: the two object models of thesis ch. 4 fitted on a
demonstrations dataset — bounding box (classes by a mixture over the boxes, K by BIC) and
shape (the objects' shape labels) — each class's primitives (K-means by silhouette on (o, h_z),
a mixture per primitive, K by BIC), and one trajectory model per strategy (DTW, a mixture over
(t, c)). Written as ``models.json`` with the settings, the seed and the dataset's hash, beside
the plots of Fig. 4.5 (pre-grasp clusters) and Fig. 4.8 (retrieved trajectories)."""

from __future__ import annotations

import json
import time
from pathlib import Path
from typing import Any

import numpy as np

from scoopcell.app.primitives.dataset import Episode, dataset_hash, read_dataset
from scoopcell.planners.primitives.library import PrimitiveModels
from scoopcell.planners.primitives.object_model import Shape, shape_properties
from scoopcell.planners.primitives.pregrasp import strategy_of
from scoopcell.planners.primitives.primitive_model import fit_box_classes, fit_class_primitives
from scoopcell.planners.primitives.trajectories import TrajectoryModel, fit_trajectory_model, relative_path

MODELS_FILE = "models.json"
PATH_SAMPLES = 40  # frames of each demonstration's reach the trajectory model is fitted on


def _reach(ep: Episode) -> np.ndarray:
    """The reach (from where it began to the fingers' closing) in its pre-grasp frame,
    resampled to ``PATH_SAMPLES`` frames (c, (n, 6))."""
    T = ep.tcp_poses()[min(ep.reach_start_frame, ep.pregrasp_frame) : ep.pregrasp_frame + 1]
    keep = np.unique(np.round(np.linspace(0, len(T) - 1, PATH_SAMPLES)).astype(int))
    return relative_path(T[keep], T[-1])


def fit_trajectories(episodes: list[Episode], seed: int) -> dict[str, TrajectoryModel]:
    """One trajectory model per strategy (of the pre-grasp each demonstration reached)."""
    by: dict[str, list[np.ndarray]] = {}
    for ep in episodes:
        by.setdefault(strategy_of(ep.pregrasp), []).append(_reach(ep))
    return {s: fit_trajectory_model(s, paths, seed) for s, paths in sorted(by.items()) if len(paths) >= 3}


def fit_models(episodes: list[Episode], seed: int = 0) -> dict[str, PrimitiveModels]:
    """Both object models from the held demonstrations."""
    eps = [e for e in episodes if e.held]
    if len(eps) < 4:
        raise ValueError(f"{len(eps)} held demonstrations: too few to fit primitives")
    P = np.stack([e.pregrasp for e in eps])
    lwh = np.stack([e.lwh_m for e in eps])
    traj = fit_trajectories(eps, seed)
    boxes = fit_box_classes(lwh, seed)
    labels = np.array(boxes.labels())
    bbox = {c: fit_class_primitives(c, P[labels == c], lwh[labels == c], seed) for c in sorted(set(labels))}
    shape: dict[str, Any] = {}
    for s in sorted({e.shape_class for e in eps if e.shape_class}):
        idx = [i for i, e in enumerate(eps) if e.shape_class == s]
        sh: Shape = s  # type: ignore[assignment]
        d = np.stack([shape_properties(sh, lwh[i]) for i in idx])
        shape[s] = fit_class_primitives(s, P[idx], d, seed)
    return {
        "bbox": PrimitiveModels("bbox", bbox, traj, boxes),
        "shape": PrimitiveModels("shape", shape, traj),
    }


def summary_of(models: dict[str, PrimitiveModels]) -> dict[str, Any]:
    """Per model and class: the primitives (strategy, demonstrations) — Table 4.2's layout."""
    return {
        name: {
            c: [
                {"primitive": p.name, "strategy": p.strategy, "demos": p.n_demos, "k": p.mixture.k}
                for p in ps
            ]
            for c, ps in m.primitives.items()
        }
        for name, m in models.items()
    }


def fit_command_body(dataset: Path, out: Path, seed: int) -> dict[str, Any]:
    """Fit, write ``models.json`` and the figures, and return the summary."""
    t0 = time.perf_counter()
    episodes = read_dataset(dataset)
    models = fit_models(episodes, seed)
    fit_s = time.perf_counter() - t0
    out.mkdir(parents=True, exist_ok=True)
    record = {
        "dataset": str(dataset),
        "dataset_sha256": dataset_hash(dataset),
        "seed": seed,
        "episodes": len(episodes),
        "fit_s": round(fit_s, 3),
        "models": {k: m.to_json() for k, m in models.items()},
    }
    (out / MODELS_FILE).write_text(json.dumps(record) + "\n", encoding="utf-8")
    from scoopcell.app.primitives.figures import plot_pregrasp_clusters, plot_trajectories

    plot_pregrasp_clusters(episodes, models, out / "fig_4_5.png")
    plot_trajectories(models, out / "fig_4_8.png")
    return {
        "out": str(out),
        "episodes": len(episodes),
        "fit_s": round(fit_s, 3),
        "box_classes": models["bbox"].box_classes.mixture.k if models["bbox"].box_classes else None,
        "primitives": summary_of(models),
        "trajectories": {s: t.mixture.k for s, t in models["bbox"].trajectories.items()},
    }


def load_models(model_dir: Path) -> dict[str, PrimitiveModels]:
    """The models ``fit`` wrote in ``model_dir``."""
    path = model_dir / MODELS_FILE
    if not path.is_file():
        raise FileNotFoundError(f"{model_dir}: no {MODELS_FILE} (run scoopcell primitives fit first)")
    data = json.loads(path.read_text(encoding="utf-8"))
    return {k: PrimitiveModels.from_json(v) for k, v in data["models"].items()}
