"""The topology analysis's figures in the thesis's layouts: Fig. 7.3 (one time step of one
trial: the up-sampled force map, its blobs, the largest blob) and Fig. 7.4 (per outcome: the
clusters' blob x and y over time, and five time instants of each of the first two clusters'
blobs on the plate). Frame S, centimetres as the thesis plots them."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np
import skimage.measure
from matplotlib.patches import Rectangle

from scoopcell.planners.contact_grid import ForceGrid
from scoopcell.planners.topology.force_maps import blob_series, upsample

COLOURS = ("tab:blue", "tab:red", "tab:green", "tab:orange", "tab:purple")


def _trial(trials: list[tuple[dict[str, Any], dict[str, np.ndarray]]], index: int) -> dict[str, np.ndarray]:
    return next(a for m, a in trials if int(m["index"]) == index)


def plot_one_map(
    path: Path,
    trials: list[tuple[dict[str, Any], dict[str, np.ndarray]]],
    grid: ForceGrid,
    analysis: dict[str, Any],
) -> None:
    """Fig. 7.3: the strongest time step of the first successful medoid trial (or of any trial)."""
    medoids = analysis["success"]["medoid_trials"] or analysis["failure"]["medoid_trials"]
    arrays = _trial(trials, medoids[0]) if medoids else trials[0][1]
    maps = arrays["object_maps_n"]
    fig, axes = plt.subplots(1, 3, figsize=(10, 4.5))
    extent = (0, grid.width_m * 100, 0, grid.length_m * 100)
    if len(maps):
        step = int(np.argmax(maps.reshape(len(maps), -1).sum(axis=1)))
        fine, _ = upsample(maps[step], grid)
        labels = skimage.measure.label(fine > analysis["threshold_n"], connectivity=2)
        largest = labels == (np.argmax(np.bincount(labels.ravel())[1:]) + 1) if labels.max() else labels > 0
        for ax, img, title in zip(
            axes, (fine, labels, largest), ("(a) force map (N)", "(b) blobs", "(c) largest blob"), strict=True
        ):
            ax.imshow(img, origin="lower", extent=extent, cmap="viridis")
            ax.set_title(title)
            ax.set_xlabel("x (cm)")
        fig.colorbar(axes[0].images[0], ax=axes[0], shrink=0.6)
    axes[0].set_ylabel("y (cm)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def _cluster_series(
    trials: list[tuple[dict[str, Any], dict[str, np.ndarray]]],
    grid: ForceGrid,
    analysis: dict[str, Any],
    key: str,
) -> dict[int, list[np.ndarray]]:
    part = analysis[key]
    out: dict[int, list[np.ndarray]] = {}
    by_index = {int(m["index"]): a for m, a in trials}
    for idx, label in zip(part["trial_indices"], part["labels"], strict=True):
        series = blob_series(by_index[idx]["object_maps_n"], grid, analysis["threshold_n"])
        out.setdefault(int(label), []).append(series)
    return out


def plot_clusters(
    path: Path,
    trials: list[tuple[dict[str, Any], dict[str, np.ndarray]]],
    grid: ForceGrid,
    analysis: dict[str, Any],
) -> None:
    """Fig. 7.4: rows (a) successful and (b) failed grasps; columns: x(t), y(t), five instants of
    cluster 1's and of cluster 2's medoid blob on the plate."""
    fig, axes = plt.subplots(2, 4, figsize=(14, 7))
    for row, key in enumerate(("success", "failure")):
        clusters = _cluster_series(trials, grid, analysis, key)
        part = analysis[key]
        by_index = {int(m["index"]): a for m, a in trials}
        for label, members in sorted(clusters.items()):
            colour = COLOURS[label % len(COLOURS)]
            for s in members:
                axes[row, 0].plot(s[:, 0] * 100, color=colour, alpha=0.15)
                axes[row, 1].plot(s[:, 1] * 100, color=colour, alpha=0.15)
        for slot, medoid in enumerate(part["medoid_trials"][:2]):
            s = blob_series(by_index[medoid]["object_maps_n"], grid, analysis["threshold_n"])
            label = part["labels"][part["trial_indices"].index(medoid)]
            colour = COLOURS[label % len(COLOURS)]
            axes[row, 0].plot(s[:, 0] * 100, color=colour, lw=2)
            axes[row, 1].plot(s[:, 1] * 100, color=colour, lw=2)
            ax = axes[row, 2 + slot]
            ax.add_patch(Rectangle((0, 0), grid.width_m * 100, grid.length_m * 100, fill=False, color="k"))
            for j, t in enumerate(np.linspace(0, len(s) - 1, 5).astype(int)):
                x0, x1, y0, y1 = s[t, 3:7] * 100
                ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, color=colour, alpha=0.15 + 0.17 * j))
            ax.set_xlim(-1, grid.width_m * 100 + 1)
            ax.set_ylim(-1, grid.length_m * 100 + 1)
            ax.set_aspect("equal")
            ax.set_title(f"cluster {slot + 1}: 5 instants")
        for unused in range(len(part["medoid_trials"][:2]), 2):
            axes[row, 2 + unused].set_axis_off()
        axes[row, 0].set_ylabel(f"({'ab'[row]}) {key}\nx (cm)")
        axes[row, 1].set_ylabel("y (cm)")
        for c in (0, 1):
            axes[row, c].set_xlabel("time step (0.1 s)")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)
