"""The learned decluttering policy: the Q-network over a heightmap, greedy or ε-greedy, and
its files (``model.pt``: the weights with the training config that made them)."""

from __future__ import annotations

import pickle
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch

from scoopcell.planners.declutter.actions import PixelAction, Primitive
from scoopcell.planners.declutter.heightmap import Heightmap, heightmap_changed
from scoopcell.planners.declutter.q_network import DeclutterQNet


@dataclass(frozen=True)
class Decision:
    """A chosen action, its Q value and whether it was an exploratory draw."""

    action: PixelAction
    q_value: float
    explored: bool


def heightmap_tensors(net: DeclutterQNet, hm: Heightmap) -> tuple[torch.Tensor, torch.Tensor]:
    """The network's padded inputs from a heightmap."""
    return net.prepare(
        torch.from_numpy(np.ascontiguousarray(hm.color)), torch.from_numpy(hm.height_m.astype(np.float32))
    )


class FutileActions:
    """Actions that did nothing on the scene now on the table: refused by the arm (the
    approach out of its reach) or run without taking anything or changing the heightmap. The
    greedy choice skips each one's neighbourhood — the same primitive, its orientation and the
    next ones on either side, within ``radius_px`` — until the heightmap changes; a greedy
    policy on an unchanged scene would otherwise choose the same action again, ten times in a
    row."""

    def __init__(self, radius_px: int = 8, rotations_either_side: int = 1) -> None:
        self.radius_px, self.either_side = radius_px, rotations_either_side
        self._hm: Heightmap | None = None
        self._actions: list[PixelAction] = []

    def note(self, action: PixelAction, hm: Heightmap) -> None:
        """``action``, chosen on ``hm``, took nothing: futile if the next heightmap is ``hm``'s
        scene unchanged (``masked`` tells)."""
        if self._hm is None or heightmap_changed(self._hm, hm):
            self._actions = []
        self._hm = hm
        self._actions.append(action)

    def masked(self, maps: dict[str, np.ndarray], hm: Heightmap) -> dict[str, np.ndarray]:
        """The Q maps with those neighbourhoods at −∞ (the same maps when ``hm`` is a new scene)."""
        if self._hm is None or not self._actions or heightmap_changed(self._hm, hm):
            return maps
        out = {k: v.copy() for k, v in maps.items()}
        for a in self._actions:
            n_rot, rows_n, cols_n = out[a.primitive].shape
            rows, cols = np.ogrid[:rows_n, :cols_n]
            disc = (rows - a.row) ** 2 + (cols - a.col) ** 2 <= self.radius_px**2
            for dk in range(-self.either_side, self.either_side + 1):
                out[a.primitive][(a.rotation + dk) % n_rot][disc] = -np.inf
        return out


class QPolicy:
    """Greedy (ε = 0) or ε-greedy choice over a ``DeclutterQNet``: the action of the largest
    Q over primitives, orientations and pixels, skipping what did nothing on this scene
    (``FutileActions``); with probability ε a random primitive, orientation and a pixel of the
    clutter (VPG explores over primitives only, keeping the argmax pixel; a random pixel of the
    empty table teaches nothing)."""

    def __init__(self, net: DeclutterQNet) -> None:
        self.net = net.eval()
        self.futile = FutileActions()

    def note_futile(self, action: PixelAction, hm: Heightmap) -> None:
        """``action`` (chosen on ``hm``) took nothing: not chosen again while the scene stays as it was."""
        self.futile.note(action, hm)

    @torch.no_grad()
    def q_maps(self, hm: Heightmap) -> dict[str, np.ndarray]:
        """Q maps (R, H, W) per primitive."""
        c, d = heightmap_tensors(self.net, hm)
        return {k: v.numpy() for k, v in self.net.q_maps(c, d).items()}

    def action_for(self, hm: Heightmap) -> PixelAction:
        """The greedy action (an ``ActionChooser`` of the served order)."""
        return self.choose(hm).action

    def choose(self, hm: Heightmap, epsilon: float = 0.0, rng: np.random.Generator | None = None) -> Decision:
        """The action for the state ``hm``."""
        raw = self.q_maps(hm)
        maps = self.futile.masked(raw, hm)
        if epsilon > 0.0 and rng is not None and rng.random() < epsilon:
            prim: Primitive = self.net.primitives[int(rng.integers(len(self.net.primitives)))]  # type: ignore[assignment]
            occupied = hm.occupied()
            cells = np.argwhere(occupied if occupied.any() else np.ones_like(occupied))
            r, c = cells[int(rng.integers(len(cells)))]
            rot = int(rng.integers(self.net.n_rotations))
            return Decision(PixelAction(prim, rot, int(r), int(c)), float(raw[prim][rot, r, c]), True)
        if all(np.isneginf(m).all() for m in maps.values()):  # every action futile here
            maps = raw
        best: tuple[float, PixelAction] | None = None
        for prim_name, m in maps.items():
            k, i, j = (int(v) for v in np.unravel_index(int(np.argmax(m)), m.shape))
            v = float(m[k, i, j])
            if best is None or v > best[0]:
                best = (v, PixelAction(prim_name, k, i, j))  # type: ignore[arg-type]
        assert best is not None
        return Decision(best[1], best[0], False)


def save_model(path: Path, net: DeclutterQNet, config: dict[str, Any]) -> None:
    """Write the weights and the training config beside them (atomically)."""
    tmp = path.with_suffix(".tmp")
    torch.save({"state_dict": net.state_dict(), "primitives": list(net.primitives), "config": config}, tmp)
    tmp.replace(path)


def load_model(path: Path) -> tuple[DeclutterQNet, dict[str, Any]]:
    """A saved policy's network (eval mode) and its training config; ValueError for a file that is not one."""
    try:
        blob = torch.load(path, map_location="cpu", weights_only=True)
        cfg = blob["config"]
        net = DeclutterQNet(
            tuple(blob["primitives"]), width=int(cfg.get("width", 32)), trunk=cfg.get("trunk", "compact")
        )
        net.load_state_dict(blob["state_dict"])
    except (KeyError, RuntimeError, TypeError, OSError, EOFError, pickle.UnpicklingError) as e:
        raise ValueError(f"{path}: not a declutter policy ({e})") from e
    return net.eval(), dict(blob["config"])
