"""The greedy policy does not choose again, on an unchanged scene, an action that took nothing
(refused by the arm, or run without effect): it would otherwise repeat it until the run's ten
failures in a row, as the grasp-only policy did on both novel test scenes."""

from __future__ import annotations

import numpy as np
import torch

from scoopcell.app.declutter.policy import QPolicy
from scoopcell.planners.declutter.heightmap import Heightmap, WorkspaceSpec
from scoopcell.planners.declutter.q_network import DeclutterQNet

WS = WorkspaceSpec()


class DepthIsQ(torch.nn.Module):
    """Q = the height: the greedy action is at the highest pixel, at every orientation."""

    def forward(self, color: torch.Tensor, ddd: torch.Tensor) -> torch.Tensor:
        return ddd[:, 0]


def _scene(*peaks: tuple[int, int, float, int]) -> Heightmap:
    """Square objects (half side in px) with a peak pixel at (row, col), height z (m)."""
    h = np.zeros((WS.pixels, WS.pixels), np.float32)
    for r, c, z, half in peaks:
        h[r - half : r + half + 1, c - half : c + half + 1] = z
        h[r, c] = z + 0.005  # the peak's own pixel
    return Heightmap(np.zeros((*h.shape, 3), np.uint8), h, WS)


def test_a_futile_action_is_not_chosen_again_until_the_scene_changes() -> None:
    net = DeclutterQNet(("grasp",))
    net.fcns["grasp"] = DepthIsQ()
    policy = QPolicy(net)
    hm = _scene((30, 30, 0.08, 3), (70, 60, 0.05, 10))
    first = policy.choose(hm).action
    assert (first.row, first.col) == (30, 30)
    policy.note_futile(first, hm)
    again = policy.choose(hm).action
    # not the futile action's neighbourhood at its orientation or the next ones
    near = abs(again.row - 30) <= 8 and abs(again.col - 30) <= 8
    turned = min((again.rotation - first.rotation) % 16, (first.rotation - again.rotation) % 16)
    assert turned > 1 or not near
    # futile at every orientation there: the other object is chosen
    for k in range(16):
        policy.note_futile(type(first)("grasp", k, 30, 30), hm)
    other = policy.choose(hm).action
    assert (other.row, other.col) == (70, 60)
    # the scene changed (an object moved): the notes no longer apply
    moved = _scene((30, 30, 0.08, 3), (70, 85, 0.05, 10))
    assert (policy.choose(moved).action.row, policy.choose(moved).action.col) == (30, 30)


class LowIsQ(torch.nn.Module):
    """Q = minus the height: the best pixels are those of the empty table."""

    def forward(self, color: torch.Tensor, ddd: torch.Tensor) -> torch.Tensor:
        return -ddd[:, 0]


def test_a_grasp_goes_for_the_clutter_however_high_the_q_of_the_empty_table() -> None:
    net = DeclutterQNet(("grasp",))
    net.fcns["grasp"] = LowIsQ()
    hm = _scene((40, 70, 0.03, 4))
    a = QPolicy(net).choose(hm).action
    assert hm.occupied()[a.row, a.col], a
    # the empty table: any pixel (nothing to go for)
    empty = Heightmap(np.zeros_like(hm.color), np.zeros_like(hm.height_m), WS)
    assert QPolicy(net).choose(empty).action.primitive == "grasp"
