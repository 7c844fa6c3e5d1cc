"""The learned decluttering policy: the Q-network over a heightmap, greedy or ε-greedy, and
its files (``model.pt``: the weights with the training config that made them)."""

from __future__ import annotations

import pickle
from collections.abc import Callable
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


Feasible = Callable[[PixelAction, Heightmap], bool]


def _disc(shape: tuple[int, int], row: int, col: int, radius_px: int) -> np.ndarray:
    rows, cols = np.ogrid[: shape[0], : shape[1]]
    return (rows - row) ** 2 + (cols - col) ** 2 <= radius_px**2


def greedy(maps: dict[str, np.ndarray]) -> tuple[float, PixelAction]:
    """The largest Q over primitives, orientations and pixels, and its action."""
    best: tuple[float, PixelAction] | None = None
    for prim_name, m in maps.items():
        k, i, j = (int(v) for v in np.unravel_index(int(np.argmax(m)), m.shape))
        v = float(m[k, i, j])
        if best is None or v > best[0]:
            best = (v, PixelAction(prim_name, k, i, j))  # type: ignore[arg-type]
    assert best is not None
    return best


def grasps_on_clutter(maps: dict[str, np.ndarray], hm: Heightmap) -> dict[str, np.ndarray]:
    """The Q maps with the grasp's pixels off the clutter (``hm.occupied()``: free table) at
    −∞, when there is clutter: a grasp goes for the object at its pixel, and on free table
    there is none. The domain the exploration draws from; pushes keep every pixel."""
    occupied = hm.occupied()
    if "grasp" not in maps or not occupied.any():
        return maps
    out = dict(maps)
    out["grasp"] = np.where(occupied[None], maps["grasp"], -np.inf)
    return out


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

    def forget(self) -> None:
        """A new scene: nothing futile yet."""
        self._hm, self._actions = None, []

    def masked(self, maps: dict[str, np.ndarray], hm: Heightmap) -> dict[str, np.ndarray]:
        """The Q maps with those neighbourhoods at −∞ (the same maps when ``hm`` is a new scene)."""
        if self._hm is None or not self._actions or heightmap_changed(self._hm, hm):
            return maps
        out = {k: v.copy() for k, v in maps.items()}
        for a in self._actions:
            n_rot = out[a.primitive].shape[0]
            disc = _disc(out[a.primitive].shape[1:], a.row, a.col, self.radius_px)
            for dk in range(-self.either_side, self.either_side + 1):
                out[a.primitive][(a.rotation + dk) % n_rot][disc] = -np.inf
        return out


class QPolicy:
    """Greedy (ε = 0) or ε-greedy choice over a ``DeclutterQNet``: the action of the largest
    Q over primitives, orientations and pixels — a grasp's pixel on the clutter
    (``grasps_on_clutter``) —, skipping what did nothing on this scene
    (``FutileActions``) and, given ``feasible`` (``planners.declutter.reach.ReachCheck``),
    what the arm would refuse: the best ``max_checks`` candidates are asked in turn, each
    refused one's neighbourhood (``refused_radius_px``, its orientation) set aside. With
    probability ε a random primitive, orientation and a pixel of the clutter, drawn again (up to
    ``max_checks`` times) while infeasible (VPG explores over primitives only, keeping the argmax
    pixel; a random pixel of the empty table teaches nothing)."""

    def __init__(
        self,
        net: DeclutterQNet,
        feasible: Feasible | None = None,
        max_checks: int = 24,
        refused_radius_px: int = 3,
    ) -> None:
        self.net = net.eval()
        self.futile = FutileActions()
        self.feasible = feasible
        self.max_checks, self.refused_radius_px = max_checks, refused_radius_px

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

    def _ok(self, action: PixelAction, hm: Heightmap) -> bool:
        return self.feasible is None or self.feasible(action, hm)

    def _explore(self, raw: dict[str, np.ndarray], hm: Heightmap, rng: np.random.Generator) -> Decision:
        occupied = hm.occupied()
        cells = np.argwhere(occupied if occupied.any() else np.ones_like(occupied))
        for _ in range(self.max_checks):
            prim: Primitive = self.net.primitives[int(rng.integers(len(self.net.primitives)))]  # type: ignore[assignment]
            r, c = cells[int(rng.integers(len(cells)))]
            action = PixelAction(prim, int(rng.integers(self.net.n_rotations)), int(r), int(c))
            if self._ok(action, hm):
                break
        return Decision(action, float(raw[action.primitive][action.rotation, action.row, action.col]), True)

    def _exploit(self, maps: dict[str, np.ndarray], hm: Heightmap) -> Decision:
        first = greedy(maps)
        if self.feasible is None:
            return Decision(first[1], first[0], False)
        maps = {k: v.copy() for k, v in maps.items()}
        best = first
        for _ in range(self.max_checks):
            if self._ok(best[1], hm):
                return Decision(best[1], best[0], False)
            a = best[1]
            maps[a.primitive][a.rotation][
                _disc(maps[a.primitive].shape[1:], a.row, a.col, self.refused_radius_px)
            ] = -np.inf
            best = greedy(maps)
            if np.isneginf(best[0]):
                break
        return Decision(first[1], first[0], False)  # none feasible: the arm refuses, noted futile

    def choose(self, hm: Heightmap, epsilon: float = 0.0, rng: np.random.Generator | None = None) -> Decision:
        """The action for the state ``hm``."""
        raw = self.q_maps(hm)
        if epsilon > 0.0 and rng is not None and rng.random() < epsilon:
            return self._explore(raw, hm, rng)
        on_clutter = grasps_on_clutter(raw, hm)
        maps = self.futile.masked(on_clutter, hm)
        if all(np.isneginf(m).all() for m in maps.values()):  # every action futile here
            maps = on_clutter
        return self._exploit(maps, hm)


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
