"""``scoopcell declutter train``: Q-learning of a decluttering policy (thesis ch. 5.2.3) from
rollouts in parallel worker processes or Ray actors (``rollout_pools``), seeded, with checkpoints and resume.

The learner keeps the online network, the fixed target network (copied every
``target_update_steps`` updates) and the transition store. Each new transition is learned
once (target y = r + γ · max Q⁻(s′)), then ``replay_per_step`` transitions drawn by rank
from the prioritised replay. Files in the output folder:

- ``train.yaml``: the training config; ``model.pt``: the newest weights with that config;
- ``checkpoint.pt``: weights, target, optimiser, step, random state (to resume);
- ``replay.npz``: the transitions and priorities (to resume; large, not shipped);
- ``transitions.jsonl``: one line per transition, appended and flushed as it comes;
- ``curve.json`` and ``learning_curve.png``: grasp success over the last 200 grasps."""

from __future__ import annotations

import copy
import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from tqdm import tqdm

from scoopcell.app.config.kinds import PACKAGE_ROOT
from scoopcell.app.declutter.config import TrainConfig, dump_yaml
from scoopcell.app.declutter.figures import learning_curve, plot_learning_curve
from scoopcell.app.declutter.policy import save_model
from scoopcell.app.declutter.replay_store import TransitionStore
from scoopcell.app.declutter.rollout_pools import ProcessRollouts, RayRollouts, RolloutPool
from scoopcell.planners.declutter.actions import PixelAction
from scoopcell.planners.declutter.q_learning import (
    LearningSettings,
    learn_step,
    make_optimizer,
    max_q,
    td_target,
)
from scoopcell.planners.declutter.q_network import DeclutterQNet


@dataclass(frozen=True)
class TrainSummary:
    """How a training run ended: transitions learned, grasp success of the last 200 grasps, wall time (s)."""

    transitions: int
    final_grasp_success: float | None
    wall_s: float
    out: Path


class Learner:
    """The networks, optimiser and store; learns one transition at a time."""

    def __init__(self, cfg: TrainConfig) -> None:
        self.cfg = cfg
        self.s: LearningSettings = cfg.learning.settings()
        torch.manual_seed(cfg.seed)
        self.net = DeclutterQNet(tuple(cfg.primitives), width=cfg.width, trunk=cfg.trunk).eval()
        self.target = copy.deepcopy(self.net).eval()
        self.opt = make_optimizer(self.net, self.s)
        self.store = TransitionStore()
        self.rng = np.random.default_rng(cfg.seed)
        self.step = 0
        self.updates = 0

    def _inputs(self, color: np.ndarray, height: np.ndarray) -> tuple[torch.Tensor, torch.Tensor]:
        return self.net.prepare(
            torch.from_numpy(np.ascontiguousarray(color)),
            torch.from_numpy(np.asarray(height, dtype=np.float32)),
        )

    def _target(self, i: int) -> float:
        st = self.store
        nxt = (
            None
            if st.terminal[i]
            else max_q(self.target, *self._inputs(st.arrays["next_color"][i], st.arrays["next_height"][i]))
        )
        return td_target(st.rewards[i], nxt, self.s.gamma)

    def _learn(self, i: int) -> tuple[float, float]:
        st = self.store
        y = self._target(i)
        loss, td = learn_step(
            self.net, self.opt, *self._inputs(st.arrays["color"][i], st.arrays["height"][i]), st.actions[i], y
        )
        st.replay.update(i, td)
        self.updates += 1
        if self.updates % self.s.target_update_steps == 0:
            self.target.load_state_dict(self.net.state_dict())
        return loss, td

    def learn(self, t: dict[str, Any], action: PixelAction, reward: float) -> float:
        """Store and learn a new transition, then the replays; the new transition's loss."""
        i = self.store.add(t, action, reward, priority=None)
        loss, _ = self._learn(i)
        for j in (
            self.store.replay.sample(self.rng, self.cfg.replay_per_step) if self.cfg.replay_per_step else []
        ):
            self._learn(int(j))
        self.step += 1
        return loss

    def save(self, out: Path) -> None:
        """Checkpoint, replay and model files."""
        blob = {
            "net": self.net.state_dict(),
            "target": self.target.state_dict(),
            "optimizer": self.opt.state_dict(),
            "step": self.step,
            "updates": self.updates,
            "rng": json.dumps(self.rng.bit_generator.state),
        }
        tmp = out / "checkpoint.tmp"
        torch.save(blob, tmp)
        tmp.replace(out / "checkpoint.pt")
        self.store.save(out / "replay.npz")
        save_model(
            out / "model.pt",
            self.net,
            {**_portable(self.cfg).model_dump(mode="json"), "trained_transitions": self.step},
        )

    def restore(self, out: Path) -> None:
        """Load a checkpoint and its replay."""
        blob = torch.load(out / "checkpoint.pt", map_location="cpu", weights_only=True)
        self.net.load_state_dict(blob["net"])
        self.target.load_state_dict(blob["target"])
        self.opt.load_state_dict(blob["optimizer"])
        self.step, self.updates = int(blob["step"]), int(blob["updates"])
        self.rng.bit_generator.state = json.loads(blob["rng"])
        self.store = TransitionStore.load(out / "replay.npz")
        if len(self.store) != self.step:
            raise ValueError(
                f"{out}: the replay holds {len(self.store)} transitions, the checkpoint {self.step}"
            )


def _portable(cfg: TrainConfig) -> TrainConfig:
    """The config with paths inside the package made relative to it (a shipped model names
    ``config/cells/...``, found from any directory by ``find_config``)."""

    def rel(p: Path) -> Path:
        try:
            return p.resolve().relative_to(PACKAGE_ROOT)
        except ValueError:
            return p

    return cfg.model_copy(update={"cell": rel(cfg.cell), "objects": rel(cfg.objects)})


def train(
    cfg: TrainConfig, out: Path, resume: bool = False, progress: bool = True, ray_address: str | None = None
) -> TrainSummary:
    """Train to ``cfg.transitions`` (continuing a checkpoint in ``out`` when ``resume``), the
    rollouts in local worker processes, or in Ray actors at ``ray_address`` (``local``: a
    private instance on this machine)."""
    torch.set_num_threads(1)
    out.mkdir(parents=True, exist_ok=True)
    learner = Learner(cfg)
    if resume and (out / "checkpoint.pt").exists():
        learner.restore(out)
        _set_aside_unlearned(out / "transitions.jsonl", learner.step)
    elif (out / "checkpoint.pt").exists():
        raise FileExistsError(f"{out} holds a training run: --resume continues it, or choose another --out")
    (out / "train.yaml").write_text(dump_yaml(_portable(cfg)))
    log = (out / "transitions.jsonl").open("a", encoding="utf-8")
    t_start = time.time()
    pool: RolloutPool = (
        RayRollouts(cfg, learner.step, ray_address) if ray_address else ProcessRollouts(cfg, learner.step)
    )
    bar = tqdm(
        total=cfg.transitions, initial=learner.step, desc="declutter train", disable=not progress, unit="act"
    )
    in_flight = 0
    try:
        weights = {k: v.clone() for k, v in learner.net.state_dict().items()}
        for w in range(pool.size):
            if learner.step + in_flight < cfg.transitions:
                pool.submit(w, weights, learner.s.epsilon(learner.step))
                in_flight += 1
        while in_flight:
            w, kind, data = pool.next_result()
            in_flight -= 1
            if kind == "error":
                raise RuntimeError(f"a rollout worker failed:\n{data}")
            info = data["info"]
            a = info["action"]
            action = PixelAction(a["primitive"], a["rotation"], a["row"], a["col"])
            loss = learner.learn(data, action, float(info["reward"]))
            info.update(
                {
                    "step": learner.step,
                    "loss": loss,
                    "epsilon": learner.s.epsilon(learner.step - 1),
                    "wall_s": time.time() - t_start,
                }
            )
            log.write(json.dumps(info, default=float) + "\n")
            log.flush()
            bar.update(1)
            if learner.step % cfg.checkpoint_every == 0:
                learner.save(out)
                _write_curve(out)
            if learner.step + in_flight < cfg.transitions:
                weights = {k: v.clone() for k, v in learner.net.state_dict().items()}
                pool.submit(w, weights, learner.s.epsilon(learner.step))
                in_flight += 1
    finally:
        bar.close()
        log.close()
        pool.close()
        learner.save(out)
        curve = _write_curve(out)
    final = curve["grasp_success"][-1] if curve["grasp_success"] else None
    return TrainSummary(learner.step, final, time.time() - t_start, out)


def _set_aside_unlearned(log: Path, step: int) -> None:
    """Transitions logged after the last checkpoint (a run stopped between two) are not in
    its replay: they move to ``transitions_after_checkpoint.jsonl`` (kept), and the log goes on
    from the checkpoint's step."""
    if not log.exists():
        return
    lines = [x for x in log.read_text().splitlines() if x.strip()]
    keep = [x for x in lines if json.loads(x)["step"] <= step]
    if len(keep) < len(lines):
        with (log.parent / "transitions_after_checkpoint.jsonl").open("a") as f:
            f.writelines(x + "\n" for x in lines[len(keep) :])
        tmp = log.with_suffix(".tmp")
        tmp.write_text("".join(x + "\n" for x in keep))
        tmp.replace(log)


def _write_curve(out: Path) -> dict[str, list[float]]:
    rows = [json.loads(line) for line in (out / "transitions.jsonl").read_text().splitlines() if line.strip()]
    curve = learning_curve(rows)
    (out / "curve.json").write_text(json.dumps(curve))
    plot_learning_curve({out.name: curve}, out / "learning_curve.png")
    return curve
