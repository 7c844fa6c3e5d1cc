"""The policy does not choose what the arm would refuse: the reach check answers as the arm
does (an approach it calls out of reach, the arm refuses; one it calls reachable, the arm moves
to), and the greedy choice goes to the best action the check lets through."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from scoopcell.app.config.objects import load_object_set
from scoopcell.app.declutter.config import load_cell
from scoopcell.app.declutter.policy import QPolicy
from scoopcell.app.declutter.session import DeclutterSession
from scoopcell.devices.errors import MotionRejected
from scoopcell.planners.declutter.actions import PixelAction
from scoopcell.planners.declutter.heightmap import Heightmap, WorkspaceSpec
from scoopcell.planners.declutter.q_network import DeclutterQNet
from tests.conftest import ROOT

WS = WorkspaceSpec()


class DepthIsQ(torch.nn.Module):
    """Q = the height: the greedy action is at the highest pixel, at every orientation."""

    def forward(self, color: torch.Tensor, ddd: torch.Tensor) -> torch.Tensor:
        return ddd[:, 0]


def _hill() -> Heightmap:
    """A cone: Q (the height) falls off from pixel (50, 50)."""
    rows, cols = np.mgrid[: WS.pixels, : WS.pixels]
    h = np.maximum(0.0, 0.08 - 0.001 * np.hypot(rows - 50, cols - 50)).astype(np.float32)
    return Heightmap(np.zeros((*h.shape, 3), np.uint8), h, WS)


def test_the_greedy_choice_is_the_best_action_the_arm_would_start() -> None:
    net = DeclutterQNet(("grasp",))
    net.fcns["grasp"] = DepthIsQ()
    asked: list[PixelAction] = []

    def feasible(a: PixelAction, hm: Heightmap) -> bool:
        asked.append(a)
        return 4 <= a.rotation <= 8 and a.col >= 45  # the arm reaches these headings, this side

    policy = QPolicy(net, feasible, max_checks=24)
    hm = _hill()
    chosen = policy.choose(hm).action
    # the peak (every orientation's best) at the first heading the arm reaches
    assert (chosen.rotation, chosen.row, chosen.col) == (4, 50, 50)
    assert 1 < len(asked) <= 24
    # nothing feasible within the checks: the plain argmax (the arm refuses it, noted futile)
    never = QPolicy(net, lambda a, hm: False, max_checks=5)
    a = never.choose(hm).action
    assert (a.row, a.col) == (50, 50)
    # exploring draws again while infeasible
    rng = np.random.default_rng(0)
    drawn = [policy.choose(hm, 1.0, rng).action for _ in range(20)]
    ok = sum(4 <= d.rotation <= 8 and d.col >= 45 for d in drawn)
    assert ok >= 18, ok  # of 20 (a single draw is feasible about one time in six)


@pytest.fixture(scope="module")
def session() -> DeclutterSession:
    s = DeclutterSession(
        load_cell(ROOT / "config/cells/ssg_iiwa_declutter.yaml"),
        load_object_set(ROOT / "config/objects/table_5_1.yaml"),
        seed=5,
    )
    yield s
    s.close()


def test_the_reach_check_answers_as_the_arm_does(session: DeclutterSession) -> None:
    session.drop_scene([session.objects["gelatin_box"]], np.random.default_rng(2))
    hm = session.observe()
    (r, c) = np.argwhere(hm.occupied()).mean(axis=0).astype(int)
    # a grasp at the object and pushes across the workspace, every orientation
    actions = [PixelAction("grasp", k, int(r), int(c)) for k in range(16)]
    actions += [
        PixelAction("push", k, row, col) for k in range(0, 16, 2) for row in (3, 96) for col in (3, 96)
    ]
    verdicts = {a: session.reach(a, hm) for a in actions}
    refused = [a for a, ok in verdicts.items() if not ok]
    reached = [a for a, ok in verdicts.items() if ok]
    assert refused and reached, "the cell should have actions both in and out of the arm's reach"
    arm = session.sim.arm
    for a in refused[:4]:
        with pytest.raises(MotionRejected):
            arm.move_to_pose(session.primitives.approach_pose(a, hm))
    for a in reached[:: max(1, len(reached) // 3)][:3]:
        arm.move_to_pose(session.primitives.approach_pose(a, hm))
        np.testing.assert_allclose(
            arm.tcp_pose()[:3, 3], session.primitives.approach_pose(a, hm)[:3, 3], atol=0.005
        )
        session.primitives.home()
