"""The learner's rules (thesis ch. 5.2.3): the Huber loss on the executed pixel only, the TD
target, SGD on one transition, rank-based prioritised replay."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from scoopcell.planners.declutter.actions import PixelAction
from scoopcell.planners.declutter.q_learning import (
    LearningSettings,
    executed_pixel_loss,
    learn_step,
    make_optimizer,
    td_target,
)
from scoopcell.planners.declutter.q_network import DeclutterQNet
from scoopcell.planners.declutter.replay import RankPrioritizedReplay


def _inputs(net: DeclutterQNet, seed: int = 0) -> tuple[torch.Tensor, torch.Tensor]:
    g = torch.Generator().manual_seed(seed)
    color = (torch.rand(100, 100, 3, generator=g) * 255).to(torch.uint8)
    height = torch.rand(100, 100, generator=g) * 0.05
    return net.prepare(color, height)


def test_the_loss_backpropagates_only_through_the_executed_pixel() -> None:
    """The gradient of the loss with respect to the Q maps is zero everywhere but at the
    executed pixel of the executed orientation."""
    torch.manual_seed(0)
    net = DeclutterQNet(("push", "grasp"))
    maps = net.q_maps(*_inputs(net), rotations=[0, 5, 9])
    grasp = maps["grasp"]
    grasp.retain_grad()
    loss = executed_pixel_loss(grasp[1], 40, 61, target=1.0)
    loss.backward()
    g = grasp.grad
    assert g is not None
    nz = torch.nonzero(g)
    assert nz.tolist() == [[1, 40, 61]]
    # the push network took no part in the loss
    assert all(p.grad is None or not p.grad.any() for p in net.fcns["push"].parameters())


def test_the_huber_loss_is_quadratic_near_and_linear_far() -> None:
    q = torch.zeros(3, 3)
    assert float(executed_pixel_loss(q, 1, 1, 0.5)) == pytest.approx(0.5 * 0.25)
    assert float(executed_pixel_loss(q, 1, 1, 3.0)) == pytest.approx(3.0 - 0.5)


def test_td_target() -> None:
    assert td_target(1.0, 0.8, 0.5) == pytest.approx(1.4)
    assert td_target(1.0, None, 0.5) == 1.0  # the scene cleared: nothing follows


@pytest.mark.parametrize("optimizer", ["sgd", "adam"])
def test_one_step_moves_the_executed_q_toward_its_target(optimizer: str) -> None:
    torch.manual_seed(1)
    net = DeclutterQNet(("grasp",)).eval()
    s = LearningSettings(lr=1e-3, optimizer=optimizer)  # type: ignore[arg-type]
    opt = make_optimizer(net, s)
    c, d = _inputs(net)
    a = PixelAction("grasp", 3, 50, 50)
    with torch.no_grad():
        before = float(net.q_maps(c, d, rotations=[3])["grasp"][0, 50, 50])
    target = before + 1.0
    for _ in range(5):
        learn_step(net, opt, c, d, a, target)
    with torch.no_grad():
        after = float(net.q_maps(c, d, rotations=[3])["grasp"][0, 50, 50])
    assert abs(after - target) < abs(before - target)


def test_epsilon_anneals_from_half_to_a_tenth() -> None:
    s = LearningSettings(epsilon_decay_steps=100)
    assert s.epsilon(0) == pytest.approx(0.5)
    assert s.epsilon(50) == pytest.approx(0.3)
    assert s.epsilon(10_000) == pytest.approx(0.1)


def test_replay_samples_by_rank_not_by_size() -> None:
    """Draws follow the ranks of the priorities (a power law), the same whatever their scale,
    and the largest error is drawn most."""
    rng = np.random.default_rng(0)
    a, b = RankPrioritizedReplay(alpha=1.0), RankPrioritizedReplay(alpha=1.0)
    pri = [0.1, 5.0, 0.3, 2.0, 0.05]
    for p in pri:
        a.add(p)
        b.add(p * 1000.0 if p > 1 else p)  # the large ones much larger: the ranks are the same
    assert np.allclose(a.rank_probabilities(), b.rank_probabilities())
    counts = np.bincount(a.sample(rng, 20_000), minlength=5) / 20_000
    order = np.argsort(-np.asarray(pri))
    assert list(np.argsort(-counts)) == list(order)
    ranks = np.arange(1, 6)
    expected = (1.0 / ranks) / np.sum(1.0 / ranks)
    assert np.allclose(counts[order], expected, atol=0.02)


def test_new_transitions_get_the_largest_priority() -> None:
    r = RankPrioritizedReplay()
    r.add(0.2)
    r.add(3.0)
    i = r.add()
    assert r.rank_probabilities()[i] == pytest.approx(max(r.rank_probabilities()))
    with pytest.raises(ValueError):
        RankPrioritizedReplay().sample(np.random.default_rng(0))


def test_a_resumed_run_sets_aside_what_its_checkpoint_never_learned(tmp_path) -> None:  # type: ignore[no-untyped-def]
    """A run stopped between checkpoints: the log's rows after the checkpoint's step move to
    their own file (nothing lost) and the log goes on from the checkpoint."""
    import json

    from scoopcell.app.declutter.train import _set_aside_unlearned

    log = tmp_path / "transitions.jsonl"
    log.write_text("".join(json.dumps({"step": k}) + "\n" for k in range(1, 8)))
    _set_aside_unlearned(log, 5)
    assert [json.loads(x)["step"] for x in log.read_text().splitlines()] == [1, 2, 3, 4, 5]
    aside = tmp_path / "transitions_after_checkpoint.jsonl"
    assert [json.loads(x)["step"] for x in aside.read_text().splitlines()] == [6, 7]


def test_the_wide_trunk_sees_what_lies_where_the_scoop_goes_down() -> None:
    """A box 12 cm from a pixel (where the SSG's tip goes down behind an object) changes that
    pixel's Q through the wide trunk's convolutions; the compact trunk's (a 6 cm view) do not
    see it. (The batch norms, which normalise over the whole image, are taken out: they couple
    every pixel to every other through the statistics alone.)"""
    h = torch.zeros(100, 100)
    color = torch.zeros(100, 100, 3, dtype=torch.uint8)
    moved = h.clone()
    moved[48:53, 8:13] = 0.05  # 40 px = 12 cm left of pixel (50, 50)
    for trunk, sees in (("compact", False), ("wide", True)):
        torch.manual_seed(0)
        net = DeclutterQNet(("grasp",), trunk=trunk).eval()  # type: ignore[arg-type]
        _without_batch_norm(net)
        with torch.no_grad():
            a = net.q_maps(*net.prepare(color, h), rotations=[0])["grasp"][0, 50, 50]
            b = net.q_maps(*net.prepare(color, moved), rotations=[0])["grasp"][0, 50, 50]
        assert (abs(float(a - b)) > 1e-6) == sees, trunk


def _without_batch_norm(module: torch.nn.Module) -> None:
    for name, child in module.named_children():
        if isinstance(child, torch.nn.BatchNorm2d):
            setattr(module, name, torch.nn.Identity())
        else:
            _without_batch_norm(child)
