"""How often the decluttering grasp primitive holds when its action is drawn at random, as the
policy's exploration draws it (thesis ch. 5); prints one JSON object. This is the floor a
learned policy starts from: the rate its first transitions teach.

- isolated: each training object dropped alone (seeded), then grasped at its centre pixel from
  ``--headings`` evenly spaced orientations; per object and in all.
- clutter: ``--scenes`` seeded 12-object training scenes, each grasped ``--grasps`` times at a
  random pixel of the clutter with a random orientation (the scene put back before each grasp).

A grasp counts as held when the physics says so (the object touching only the hand after the
lift); the hand's own verdict (finger motor) is counted beside it.

Usage: .venv/bin/python benchmarks/declutter_grasp.py [--train-config FILE] [--headings 4]
[--scenes 4] [--grasps 6] [--seed 7] [--skip-isolated]
"""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402

from scoopcell.app.config.objects import load_object_set  # noqa: E402
from scoopcell.app.declutter.config import load_cell, load_train_config  # noqa: E402
from scoopcell.app.declutter.scenes import PlacedEntry, random_scene  # noqa: E402
from scoopcell.app.declutter.session import DeclutterSession  # noqa: E402
from scoopcell.planners.declutter.actions import PixelAction  # noqa: E402
from scoopcell.planners.declutter.ssg_rules import free_table_behind_m  # noqa: E402

STOPPED_HIGH_M = 0.02  # a descent that ended this far above its target stopped on something


def _grasp(sess: DeclutterSession, entries: list[PlacedEntry], row: int, col: int, k: int) -> dict:
    """One grasp on the scene ``entries``: held (physics), the hand's verdict, executed, whether
    the heightmap showed free table for the tip behind the pixel (``free_table_behind_m``), and
    whether the descent stopped over ``STOPPED_HIGH_M`` above its target (on something, not the
    table). The scene is put back and seen afresh first."""
    sess.place_scene(entries)
    hm = sess.observe()
    action = PixelAction("grasp", k, row, col)
    p = sess.primitives
    free = free_table_behind_m(hm, action.point_m(hm), action.yaw_rad, p.spec, p.rules)  # type: ignore[union-attr]
    result, _ = sess.execute(action, hm)
    d = result.details
    return {
        "held": result.physics_success,
        "said": result.motor_success,
        "executed": result.executed,
        "free_band": free is not None,
        "stopped_high": result.executed
        and d.get("contact_z_m", 0.0) - d.get("target_z_m", 0.0) > STOPPED_HIGH_M,
    }


def isolated(sess: DeclutterSession, names: list[str], headings: int, rng: np.random.Generator) -> dict:
    """Each object alone, grasped at its centre pixel from ``headings`` orientations."""
    per: dict[str, int] = {}
    motor = 0
    for name in names:
        sess.drop_scene([sess.objects[name]], rng, area_fraction=0.3)
        entries = sess.scene_entries()
        if not entries:
            continue
        row, col = sess.cell.workspace.world_to_pixel(np.asarray(entries[0].position_m[:2]))
        per[name] = 0
        for k in range(0, 16, 16 // headings):
            g = _grasp(sess, entries, row, col, k)
            per[name] += int(g["held"])
            motor += int(g["said"])
        print(f"isolated {name}: {per[name]}/{headings}", file=sys.stderr, flush=True)
    return {"held": sum(per.values()), "of": len(per) * headings, "motor_held": motor, "per_object": per}


def clutter(
    sess: DeclutterSession, names: list[str], scenes: int, grasps: int, rng: np.random.Generator
) -> dict:
    """Random grasps (a pixel of the clutter, an orientation) on seeded 12-object scenes; with
    how many found no free table for the tip behind the pixel, and how those fared."""
    held = motor = executed = n = 0
    no_band = {"executed": 0, "held": 0, "stopped_high": 0}
    for s in range(scenes):
        sess.drop_scene(random_scene(sess.objects, names, 12, rng), rng)
        entries = sess.scene_entries()
        for _ in range(grasps):
            sess.place_scene(entries)
            occupied = np.argwhere(sess.observe().occupied())  # as the exploration's draw
            if len(occupied) == 0:
                break
            row, col = occupied[int(rng.integers(len(occupied)))]
            g = _grasp(sess, entries, int(row), int(col), int(rng.integers(16)))
            held, motor, n = held + int(g["held"]), motor + int(g["said"]), n + 1
            executed += int(g["executed"])
            if g["executed"] and not g["free_band"]:
                no_band["executed"] += 1
                no_band["held"] += int(g["held"])
                no_band["stopped_high"] += int(g["stopped_high"])
        print(f"clutter scene {s}: {held}/{n} so far", file=sys.stderr, flush=True)
    return {"held": held, "of": n, "motor_held": motor, "executed": executed, "no_free_band": no_band}


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--train-config", type=Path, default=ROOT / "config/declutter/train_ssg_grasp_only.yaml")
    ap.add_argument("--headings", type=int, default=4)
    ap.add_argument("--scenes", type=int, default=4)
    ap.add_argument("--grasps", type=int, default=6)
    ap.add_argument("--seed", type=int, default=7)
    ap.add_argument("--skip-isolated", action="store_true")
    a = ap.parse_args()
    cfg = load_train_config(a.train_config)
    sess = DeclutterSession(load_cell(cfg.cell), load_object_set(cfg.objects), seed=0)
    try:
        rng = np.random.default_rng(a.seed)
        out: dict = {"cell": str(cfg.cell), "seed": a.seed}
        if not a.skip_isolated:
            out["isolated"] = isolated(sess, list(cfg.training_objects), a.headings, rng)
        out["clutter"] = clutter(sess, list(cfg.training_objects), a.scenes, a.grasps, rng)
    finally:
        sess.close()
    print(json.dumps(out))
    return 0


if __name__ == "__main__":
    sys.exit(main())
