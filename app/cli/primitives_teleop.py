"""``scoopcell demos record``: one teleoperated demonstration on the simulated bench — keys from
the PyBullet GUI (``GuiKeys``) or an input file — written as a one-episode dataset, the keys
obeyed beside it (``input.jsonl``, which replays the same episode)."""

from __future__ import annotations

import json
import time
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pybullet

from scoopcell.app.cli.primitives_bench import Placement, grasp_on_bench
from scoopcell.app.primitives.dataset import write_dataset
from scoopcell.app.primitives.teleop import KEYS, FileKeys, KeySource, TeleopChooser
from scoopcell.sim_cell.physics_world import PhysicsWorld

FPS = 25


@dataclass
class GuiKeys:
    """Keys pressed in the PyBullet GUI window of ``world`` (the world steps while it waits)."""

    world: PhysicsWorld

    def presses(self) -> Iterator[tuple[float, str]]:
        """Each key pressed (of ``teleop.KEYS``), as it comes."""
        t0 = time.monotonic()
        while True:
            for code, state in self.world.bc.getKeyboardEvents().items():
                key = chr(code) if 0 < code < 128 else ""
                if state & pybullet.KEY_WAS_TRIGGERED and key in KEYS:
                    yield time.monotonic() - t0, key
            self.world.step(4)
            time.sleep(0.01)


def record_teleop(
    cell_path: Path,
    objects_path: Path,
    object_name: str,
    out: Path,
    input_path: Path | None,
    seed: int,
    save_input: Path | None = None,
) -> dict[str, Any]:
    """Run one teleoperated grasp (replayed from ``input_path``, or live in the GUI when it is
    None) and write its episode; the summary of the episode."""
    chooser: list[TeleopChooser] = []

    def make(arm: Any, hand: Any, world: PhysicsWorld) -> TeleopChooser:
        source: KeySource = FileKeys(input_path) if input_path is not None else GuiKeys(world)
        chooser.append(TeleopChooser(arm, hand, source, lambda: world.time_s))
        return chooser[0]

    g = grasp_on_bench(
        cell_path,
        objects_path,
        object_name,
        Placement(0.0, 0.0, 0.0),
        make,
        seed,
        fps=FPS,
        user="operator",
        source="teleop",
        gui=input_path is None,
    )
    if g.episode is not None:
        write_dataset(out, [g.episode], FPS, {"synthetic": False})
    log = chooser[0].log if chooser else []
    out.mkdir(parents=True, exist_ok=True)
    for path in (out / "input.jsonl", *((save_input,) if save_input else ())):
        path.write_text("".join(json.dumps(r) + "\n" for r in log), encoding="utf-8")
    ep = g.episode
    return {
        "dataset": str(out),
        "held": bool(ep is not None and ep.held),
        "keys": len(log),
        "failed_in": g.report.failed_in,
        "reason": g.report.reason,
        "pregrasp": None if ep is None else [round(float(v), 4) for v in ep.pregrasp],
        "frames": None if ep is None else len(ep.timestamps_s),
    }
