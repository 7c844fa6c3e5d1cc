"""A short seeded training run on a one-object scene (the SSG, grasp-only) learns to grasp
the object better than chance: its greedy policy succeeds more often than random grasps
near the object, on new drops of the same object."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from scoopcell.app.cli.main import main
from scoopcell.app.config.objects import load_object_set
from scoopcell.app.declutter.config import load_cell
from scoopcell.app.declutter.policy import QPolicy, load_model
from scoopcell.app.declutter.session import DeclutterSession
from tests.conftest import ROOT

OBJECT = "small_cylinder"


@pytest.fixture(scope="module")
def trained(tmp_path_factory: pytest.TempPathFactory) -> Path:
    # one worker (a seeded, repeatable run); γ = 0: on a one-object scene a held grasp ends the
    # scene, and a missed one leaves the same scene, so the grasp alone is the task
    tmp = tmp_path_factory.mktemp("declutter_train")
    cfg = tmp / "train.yaml"
    cfg.write_text(
        "kind: declutter\n"
        f"cell: {ROOT / 'config/cells/ssg_iiwa_declutter.yaml'}\n"
        f"objects: {ROOT / 'config/objects/table_5_1.yaml'}\n"
        f"training_objects: [{OBJECT}]\nprimitives: [grasp]\nobjects_per_scene: 1\n"
        "transitions: 30\nworkers: 1\nseed: 3\nreplay_per_step: 2\ncheckpoint_every: 15\n"
        "trunk: wide\nlearning: {gamma: 0.0, optimizer: adam, lr: 0.001, weight_decay: 0.00002, epsilon_decay_steps: 20}\n"
    )
    out = tmp / "model"
    assert main(["declutter", "train", str(cfg), "--out", str(out), "--no-progress", "--json"]) == 0
    return out


def _success_rate(session: DeclutterSession, choose, seeds: range) -> float:
    ok = 0
    for s in seeds:
        rng = np.random.default_rng(s)
        session.drop_scene([session.objects[OBJECT]], rng)
        hm = session.observe()
        result, _ = session.execute(choose(hm, rng), hm)
        ok += int(result.physics_success)
    return ok / len(seeds)


def test_a_short_training_learns_to_grasp_better_than_chance(trained: Path) -> None:
    rows = [json.loads(x) for x in (trained / "transitions.jsonl").read_text().splitlines()]
    assert len(rows) == 30 and (trained / "learning_curve.png").is_file()
    net, cfg = load_model(trained / "model.pt")
    assert cfg["trained_transitions"] == 30
    policy = QPolicy(net)
    session = DeclutterSession(
        load_cell(ROOT / "config/cells/ssg_iiwa_declutter.yaml"),
        load_object_set(ROOT / "config/objects/table_5_1.yaml"),
        seed=11,
    )
    try:
        greedy = _success_rate(session, lambda hm, rng: policy.choose(hm).action, range(100, 108))
        chance = _success_rate(session, lambda hm, rng: policy.choose(hm, 1.0, rng).action, range(100, 108))
    finally:
        session.close()
    assert greedy > chance, (greedy, chance)


def test_training_resumes_from_its_checkpoint(trained: Path) -> None:
    """--resume continues to a larger count; a second run into the same folder without it is refused."""
    cfg = trained / "train.yaml"
    assert main(["declutter", "train", str(cfg), "--out", str(trained), "--no-progress"]) == 2
    assert (
        main(
            [
                "declutter",
                "train",
                str(cfg),
                "--out",
                str(trained),
                "--resume",
                "--transitions",
                "32",
                "--no-progress",
            ]
        )
        == 0
    )
    rows = [json.loads(x) for x in (trained / "transitions.jsonl").read_text().splitlines()]
    assert [r["step"] for r in rows] == list(range(1, 33))
    fig = trained / "curves.png"
    assert main(["declutter", "curves", str(trained), "--out", str(fig)]) == 0 and fig.stat().st_size > 10_000
    assert main(["declutter", "curves", str(trained / "nowhere"), "--out", str(fig)]) == 2


def test_training_on_ray_actors_gives_the_runs_transitions(tmp_path: Path, trained: Path) -> None:
    """The same seeded training with its rollout worker as a Ray actor on a private local
    instance acts and learns as the process worker did: the same first transitions."""
    pytest.importorskip("ray")
    cfg = tmp_path / "train.yaml"
    cfg.write_text((trained / "train.yaml").read_text())
    out = tmp_path / "ray_model"
    argv = ["declutter", "train", str(cfg), "--out", str(out), "--transitions", "4", "--no-progress"]
    assert main([*argv, "--ray", "local"]) == 0
    ray_rows = [json.loads(x) for x in (out / "transitions.jsonl").read_text().splitlines()]
    proc_rows = [json.loads(x) for x in (trained / "transitions.jsonl").read_text().splitlines()][:4]
    assert [r["step"] for r in ray_rows] == [1, 2, 3, 4]
    assert [(r["action"], r["reward"]) for r in ray_rows] == [(r["action"], r["reward"]) for r in proc_rows]
    assert (out / "model.pt").is_file() and (out / "checkpoint.pt").is_file()
