"""The figures of thesis ch. 4: Fig. 4.5 (the demonstrations' pre-grasp positions in the object
frame, coloured by primitive, per class of each model) and Fig. 4.8 (each strategy's retrieved
path in its pre-grasp frame, position and orientation over t)."""

from __future__ import annotations

from pathlib import Path

import numpy as np

from scoopcell.app.primitives.dataset import Episode
from scoopcell.planners.primitives.library import PrimitiveModels


def plot_pregrasp_clusters(episodes: list[Episode], models: dict[str, PrimitiveModels], path: Path) -> None:
    """Fig. 4.5: per class of the shape model, the held demonstrations' pre-grasp positions
    (mm, object frame), coloured by the strategy each belongs to."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from scoopcell.planners.primitives.pregrasp import strategy_of

    classes = sorted(models["shape"].primitives)
    fig = plt.figure(figsize=(4 * max(len(classes), 1), 4))
    colours = {"A": "tab:red", "B": "tab:blue", "C": "tab:green"}
    for i, c in enumerate(classes):
        ax = fig.add_subplot(1, max(len(classes), 1), i + 1, projection="3d")
        for e in episodes:
            if e.held and e.shape_class == c:
                p = e.pregrasp
                ax.scatter(*(p[:3] * 1e3), color=colours[strategy_of(p)], s=8)
        ax.set_title(f"{c} (A red, B blue, C green)")
        ax.set_xlabel("x mm")
        ax.set_ylabel("y mm")
        ax.set_zlabel("z mm")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)


def plot_trajectories(models: dict[str, PrimitiveModels], path: Path) -> None:
    """Fig. 4.8: each strategy's path by GMR over t, in its pre-grasp frame."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    traj = models["bbox"].trajectories
    fig, axes = plt.subplots(2, 3, figsize=(12, 6), sharex=True)
    labels = ["x (m)", "y (m)", "z (m)", "rx (rad)", "ry (rad)", "rz (rad)"]
    colours = {"A": "tab:red", "B": "tab:blue", "C": "tab:green"}
    t = np.linspace(0.0, 1.0, 50)
    for s, m in sorted(traj.items()):
        c = m.path(50)
        for j, ax in enumerate(axes.flat):
            ax.plot(t, c[:, j], color=colours.get(s, "k"), label=f"Str. {s}")
            ax.set_ylabel(labels[j])
    axes[0, 0].legend()
    for ax in axes[1]:
        ax.set_xlabel("t")
    fig.tight_layout()
    fig.savefig(path, dpi=90)
    plt.close(fig)
