"""Benchmark of the decluttering policy (thesis ch. 5); prints one JSON object.

- decision_ms_grasp_only / decision_ms_push_grasp: one action chosen (16 orientations × the
  policy's primitives, argmax) from a heightmap of a 12-object training scene, one core,
  median of 20 (target ≤ 300 ms; a DenseNet-121 pair would take ~2.7 s here), with the
  training config's trunk; the same with the other trunk under ``_compact`` / ``_wide``.
- decision_ms_shipped_with_reach / _p90: the shipped grasp-only policy's whole choice on 8
  heightmaps of 12-object training scenes, the arm's reach check included (each candidate's
  approach asked of the kinematics until one is reachable), median and 90th percentile.
- train_transitions_per_hour: a short real training run (SSG, grasp-only, 12-object scenes,
  ``--workers`` rollout processes, the learner in this process) from its own wall clock.

Usage: .venv/bin/python benchmarks/declutter.py [--transitions 30] [--workers 2]
Run it on an idle machine.
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import numpy as np  # noqa: E402
import torch  # noqa: E402

from scoopcell.app.config.objects import load_object_set  # noqa: E402
from scoopcell.app.declutter.config import load_cell, load_train_config  # noqa: E402
from scoopcell.app.declutter.policy import QPolicy, load_model  # noqa: E402
from scoopcell.app.declutter.scenes import random_scene  # noqa: E402
from scoopcell.app.declutter.session import DeclutterSession  # noqa: E402
from scoopcell.app.declutter.train import train  # noqa: E402
from scoopcell.planners.declutter.q_network import DeclutterQNet  # noqa: E402


def decision_ms(primitives: tuple[str, ...], hm, trunk: str) -> float:  # type: ignore[no-untyped-def]
    policy = QPolicy(DeclutterQNet(primitives, trunk=trunk))  # type: ignore[arg-type]
    policy.choose(hm)
    times = []
    for _ in range(20):
        t0 = time.perf_counter()
        policy.choose(hm)
        times.append(time.perf_counter() - t0)
    return round(1000 * float(np.median(times)), 1)


def decision_with_reach_ms(session: DeclutterSession, hms: list) -> tuple[float, float]:  # type: ignore[type-arg]
    net, _ = load_model(ROOT / "models/declutter/ssg_grasp_only/model.pt")
    times = []
    for hm in hms:
        policy = QPolicy(net, session.reach)
        policy.choose(hm)
        for _ in range(3):
            t0 = time.perf_counter()
            policy.choose(hm)
            times.append(time.perf_counter() - t0)
    return round(1000 * float(np.median(times)), 1), round(1000 * float(np.percentile(times, 90)), 1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--transitions", type=int, default=30, help="(default: %(default)s)")
    ap.add_argument("--workers", type=int, default=2, help="(default: %(default)s)")
    args = ap.parse_args()
    torch.set_num_threads(1)
    cfg = load_train_config(ROOT / "config/declutter/train_ssg_grasp_only.yaml")
    objects = load_object_set(cfg.objects)
    session = DeclutterSession(load_cell(cfg.cell), objects, seed=0)
    rng = np.random.default_rng(0)
    hms = []
    for _ in range(8):
        session.drop_scene(random_scene(objects, cfg.training_objects, 12, rng), rng)
        hms.append(session.observe())
    hm = hms[0]
    out: dict[str, float] = {}
    out["decision_ms_shipped_with_reach"], out["decision_ms_shipped_with_reach_p90"] = decision_with_reach_ms(
        session, hms
    )
    session.close()
    for trunk in (cfg.trunk, *({"compact", "wide"} - {cfg.trunk})):
        suffix = "" if trunk == cfg.trunk else f"_{trunk}"
        out[f"decision_ms_grasp_only{suffix}"] = decision_ms(("grasp",), hm, trunk)
        out[f"decision_ms_push_grasp{suffix}"] = decision_ms(("push", "grasp"), hm, trunk)
    with tempfile.TemporaryDirectory() as tmp:
        run = cfg.model_copy(
            update={"transitions": args.transitions, "workers": args.workers, "checkpoint_every": 10_000}
        )
        s = train(run, Path(tmp) / "bench", progress=False)
    out["train_transitions_per_hour"] = round(3600.0 * s.transitions / s.wall_s)
    out["train_wall_s"] = round(s.wall_s, 1)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
