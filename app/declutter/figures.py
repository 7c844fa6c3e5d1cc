"""The decluttering figures: learning curves in the layout of thesis Fig. 5.5 (grasp success
over training steps, a moving window of the last 200 grasps, with the final rates of Zeng et
al.'s Fig. 5 as reference marks) and the Table 5.2 layout of an evaluation."""

from __future__ import annotations

from pathlib import Path
from typing import Any

WINDOW = 200
# Final grasp success of VPG's simulated learning curves (Zeng et al. 2018, Fig. 5), as thesis
# Fig. 5.5 marks them; read off the plot, so approximate.
VPG_FINAL_SUCCESS = {"grasp_only": 0.58, "push_grasp": 0.73}
# Thesis Table 5.2, percent: per scene and all, (completion, action efficiency, grasp success)
THESIS_TABLE_5_2 = {
    "push_grasp": {
        "1": (75.3, 69.1, 82.8),
        "2": (68.9, 65.4, 78.5),
        "3": (74.5, 68.3, 82.4),
        "4": (74.9, 66.0, 81.5),
        "all": (73.4, 67.2, 81.3),
    },
    "grasp_only": {
        "1": (82.0, 85.1, 85.1),
        "2": (79.0, 84.6, 84.6),
        "3": (81.4, 85.4, 85.4),
        "4": (80.4, 87.3, 87.3),
        "all": (80.7, 85.6, 85.6),
    },
}


def learning_curve(rows: list[dict[str, Any]], window: int = WINDOW) -> dict[str, list[float]]:
    """Grasp success after each grasp (hand's verdict and physics'), over the last ``window``
    grasps, against the training step at which it was made."""
    steps: list[float] = []
    motor: list[float] = []
    physics: list[float] = []
    recent: list[tuple[bool, bool]] = []
    for r in rows:
        if r["action"]["primitive"] != "grasp":
            continue
        recent.append((bool(r["motor_success"]), bool(r["physics_success"])))
        recent = recent[-window:]
        steps.append(float(r["step"]))
        motor.append(sum(m for m, _ in recent) / len(recent))
        physics.append(sum(p for _, p in recent) / len(recent))
    return {"step": steps, "grasp_success": motor, "physics_grasp_success": physics}


def plot_learning_curve(curves: dict[str, dict[str, list[float]]], path: Path) -> None:
    """Fig. 5.5's layout: one line per run (label → curve), VPG's final rates as stars."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.0))
    colors = {"grasp_only": "tab:red", "push_grasp": "tab:blue"}
    x_end = 1.0
    for label, c in curves.items():
        if not c["step"]:
            continue
        kind = "push_grasp" if "push" in label else "grasp_only"
        style = "-" if label.startswith("ssg") or len(curves) == 1 else "--"
        ax.plot(c["step"], c["grasp_success"], style, color=colors[kind], label=label)
        x_end = max(x_end, c["step"][-1])
    for kind, v in VPG_FINAL_SUCCESS.items():
        ax.plot(
            [x_end],
            [v],
            "*",
            color=colors[kind],
            markersize=12,
            label=f"VPG final ({kind.replace('_', '-')})",
        )
    ax.set_xlabel("training step (actions)")
    ax.set_ylabel(f"grasp success (last {WINDOW} grasps)")
    ax.set_ylim(0.0, 1.0)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    tmp = path.with_name(path.stem + ".tmp.png")
    fig.savefig(tmp, dpi=120)
    plt.close(fig)
    tmp.replace(path)
