"""The Q-learning rules of thesis ch. 5.2.3 (VPG's): the target y = r + γ · max Q⁻(s′, ·) of a
fixed target network (y = r when the scene was cleared), the Huber loss on the executed pixel
alone (every other pixel backpropagates zero), SGD with momentum and weight decay, ε-greedy
exploration annealed from 0.5 to 0.1."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

import torch
from torch.nn import functional

from scoopcell.planners.declutter.actions import PixelAction
from scoopcell.planners.declutter.q_network import DeclutterQNet

OptimizerKind = Literal["sgd", "adam"]
GRASP_REWARD = 1.0
PUSH_REWARD = 0.5


@dataclass(frozen=True)
class LearningSettings:
    """The learner's constants (thesis ch. 5.2.3): discount γ, the optimiser (the thesis's SGD
    with momentum, or Adam) with its learning rate and weight decay (2⁻⁵), ε from
    ``epsilon_start`` to ``epsilon_end`` over ``epsilon_decay_steps`` transitions, target
    network copied every ``target_update_steps`` updates."""

    gamma: float = 0.5
    optimizer: OptimizerKind = "sgd"
    lr: float = 1e-4
    momentum: float = 0.9
    weight_decay: float = 2.0**-5
    epsilon_start: float = 0.5
    epsilon_end: float = 0.1
    epsilon_decay_steps: int = 1000
    target_update_steps: int = 50

    def epsilon(self, step: int) -> float:
        """ε after ``step`` transitions (linear anneal, then flat)."""
        f = min(max(step, 0) / max(self.epsilon_decay_steps, 1), 1.0)
        return self.epsilon_start + (self.epsilon_end - self.epsilon_start) * f


def make_optimizer(net: DeclutterQNet, s: LearningSettings) -> torch.optim.Optimizer:
    """The settings' optimiser: the thesis's SGD with momentum and weight decay, or Adam with
    the same learning rate and weight decay (``momentum`` unused). The thesis's SGD at 1e-4
    tunes VPG's ImageNet-trained trunks; our trunk starts from scratch, and in a few thousand
    updates SGD leaves it where it began."""
    if s.optimizer == "adam":
        return torch.optim.Adam(net.parameters(), lr=s.lr, weight_decay=s.weight_decay)
    return torch.optim.SGD(net.parameters(), lr=s.lr, momentum=s.momentum, weight_decay=s.weight_decay)


def executed_pixel_loss(q_maps: torch.Tensor, row: int, col: int, target: float) -> torch.Tensor:
    """The Huber loss between the Q value at the executed pixel of one orientation's map
    (H, W) and its target; the other pixels get no gradient."""
    return functional.huber_loss(q_maps[row, col], torch.tensor(target, dtype=q_maps.dtype), delta=1.0)


@torch.no_grad()
def max_q(net: DeclutterQNet, color: torch.Tensor, ddd: torch.Tensor) -> float:
    """max over primitives, orientations and pixels of Q(s, ·) (network in eval mode)."""
    maps = net.q_maps(color, ddd)
    return float(max(m.max() for m in maps.values()))


def td_target(reward: float, next_max_q: float | None, gamma: float) -> float:
    """y = r + γ · max Q⁻(s′) (just r for a terminal transition: ``next_max_q`` None)."""
    return reward if next_max_q is None else reward + gamma * next_max_q


def learn_step(
    net: DeclutterQNet,
    optimizer: torch.optim.Optimizer,
    color: torch.Tensor,
    ddd: torch.Tensor,
    action: PixelAction,
    target: float,
) -> tuple[float, float]:
    """One SGD step on one transition: forward the executed orientation of the executed
    primitive (training mode), Huber on the executed pixel, backward, step. (loss, |TD error|)."""
    net.train()
    q = net.q_maps(color, ddd, rotations=[action.rotation], primitive=action.primitive)[action.primitive][0]
    loss = executed_pixel_loss(q, action.row, action.col, target)
    optimizer.zero_grad()
    loss.backward()  # type: ignore[no-untyped-call]
    optimizer.step()
    net.eval()
    return float(loss.detach()), abs(float(q[action.row, action.col].detach()) - target)
