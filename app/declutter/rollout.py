"""A rollout worker process for training: its own simulated cell acting with the newest
weights the learner sends, one transition per request (the state, the action, the reward and
the next state), new training scenes as the thesis made them (12 random objects of the
training set; a new scene when cleared or after 10 failed actions in a row)."""

from __future__ import annotations

import time
import traceback
from dataclasses import asdict
from multiprocessing.connection import Connection
from typing import Any

import numpy as np
import torch

from scoopcell.app.config.objects import load_object_set
from scoopcell.app.declutter.config import TrainConfig, load_cell
from scoopcell.app.declutter.policy import QPolicy
from scoopcell.app.declutter.scenes import random_scene
from scoopcell.app.declutter.session import DeclutterSession
from scoopcell.planners.declutter.heightmap import Heightmap
from scoopcell.planners.declutter.q_network import DeclutterQNet


class SceneRunner:
    """One worker's cell and scene state."""

    def __init__(self, cfg: TrainConfig, seed: int) -> None:
        self.cfg = cfg
        self.objects = load_object_set(cfg.objects)
        self.session = DeclutterSession(load_cell(cfg.cell), self.objects, seed=seed)
        self.net = DeclutterQNet(tuple(cfg.primitives), width=cfg.width, trunk=cfg.trunk)
        self.policy = QPolicy(self.net, self.session.reach)
        self.rng = np.random.default_rng(seed)
        self.failures = 0
        self.scene = 0
        self.hm: Heightmap | None = None

    def _new_scene(self) -> Heightmap:
        for _ in range(20):  # a drop may send everything off the table: drop again
            picks = random_scene(
                self.objects, self.cfg.training_objects, self.cfg.objects_per_scene, self.rng
            )
            self.session.drop_scene(picks, self.rng)
            if self.session.objects_left > 0:
                break
        self.scene += 1
        self.failures = 0
        return self.session.observe()

    def step(self, epsilon: float) -> dict[str, Any]:
        """Act once; the transition as plain data."""
        if (
            self.hm is None
            or self.session.objects_left == 0
            or self.hm.looks_clear()  # what is left lies beyond the camera's map
            or self.failures >= self.cfg.max_failures_in_row
        ):
            self.hm = self._new_scene()
        t0 = time.perf_counter()
        before = self.hm
        decision = self.policy.choose(before, epsilon, self.rng)
        decide_s = time.perf_counter() - t0
        result, after = self.session.execute(decision.action, before)
        if not result.motor_success:  # futile if the scene is also unchanged (the policy checks)
            self.policy.note_futile(decision.action, before)
        self.failures = 0 if result.reward > 0 else self.failures + 1
        self.hm = after
        info = asdict(result)
        info["action"] = asdict(result.action)
        return {
            "color": before.color,
            "height": before.height_m.astype(np.float16),
            "next_color": after.color,
            "next_height": after.height_m.astype(np.float16),
            "terminal": result.cleared,
            "info": {
                **info,
                "scene": self.scene,
                "explored": decision.explored,
                "q": decision.q_value,
                "decide_s": decide_s,
                "step_s": time.perf_counter() - t0,
            },
        }


class RolloutActor:
    """A rollout worker as a Ray actor's body (``app.declutter.rollout_pools.RayRollouts``):
    one simulated cell stepping with the weights it is sent."""

    def __init__(self, cfg_json: str, seed: int) -> None:
        torch.set_num_threads(1)
        self.runner = SceneRunner(TrainConfig.model_validate_json(cfg_json), seed)

    def act(self, weights: dict[str, Any] | None, epsilon: float) -> tuple[str, Any]:
        """``("transition", data)``, or ``("error", traceback)`` when the step failed."""
        try:
            if weights is not None:
                self.runner.net.load_state_dict(weights)
                self.runner.net.eval()
            return "transition", self.runner.step(float(epsilon))
        except Exception:  # reported to the learner, which saves and stops
            return "error", traceback.format_exc()


def rollout_worker(conn: Connection, cfg_json: str, seed: int) -> None:
    """The worker's loop: ``("act", weights | None, epsilon)`` → ``("transition", data)``;
    ``("stop",)`` ends it; an exception is sent back as ``("error", traceback)``."""
    try:
        actor = RolloutActor(cfg_json, seed)
        while True:
            msg = conn.recv()
            if msg[0] == "stop":
                break
            _, weights, epsilon = msg
            reply = actor.act(weights, epsilon)
            conn.send(reply)
            if reply[0] == "error":
                break
    except (EOFError, KeyboardInterrupt):
        pass
    except Exception:  # reported to the learner, which saves and stops
        conn.send(("error", traceback.format_exc()))
    finally:
        conn.close()
