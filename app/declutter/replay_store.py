"""The learner's store of transitions (heightmaps as uint8 colour and float16 height, the
action, reward, terminal flag) with the rank-based priorities, saved beside the checkpoint so
a resumed run replays what was learned before."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from scoopcell.planners.declutter.actions import PRIMITIVES, PixelAction
from scoopcell.planners.declutter.replay import RankPrioritizedReplay

_KEYS = ("color", "height", "next_color", "next_height")


class TransitionStore:
    """Transitions in arrival order, addressed by index, and their replay priorities."""

    def __init__(self, alpha: float = 0.7) -> None:
        self.arrays: dict[str, list[np.ndarray]] = {k: [] for k in _KEYS}
        self.actions: list[PixelAction] = []
        self.rewards: list[float] = []
        self.terminal: list[bool] = []
        self.replay = RankPrioritizedReplay(alpha)

    def __len__(self) -> int:
        return len(self.actions)

    def add(self, t: dict[str, Any], action: PixelAction, reward: float, priority: float | None) -> int:
        """Store one transition with its first priority (None: the largest so far); its index."""
        for k in _KEYS:
            self.arrays[k].append(np.asarray(t[k]))
        self.actions.append(action)
        self.rewards.append(float(reward))
        self.terminal.append(bool(t["terminal"]))
        return self.replay.add(priority)

    def save(self, path: Path) -> None:
        """Write everything to one ``.npz`` (atomically)."""
        tmp = path.with_name(path.stem + ".tmp.npz")
        acts = np.array(
            [[PRIMITIVES.index(a.primitive), a.rotation, a.row, a.col] for a in self.actions], dtype=np.int32
        ).reshape(-1, 4)
        payload: dict[str, Any] = {k: np.asarray(v) for k, v in self.arrays.items()}
        payload.update(
            actions=acts,
            rewards=np.asarray(self.rewards, dtype=np.float32),
            terminal=np.asarray(self.terminal, dtype=bool),
            priorities=np.asarray(self.replay.state(), dtype=np.float64),
        )
        np.savez_compressed(tmp, **payload)
        tmp.replace(path)

    @classmethod
    def load(cls, path: Path, alpha: float = 0.7) -> TransitionStore:
        """A store saved by ``save``."""
        store = cls(alpha)
        with np.load(path) as z:
            for k in _KEYS:
                store.arrays[k] = list(z[k])
            store.actions = [
                PixelAction(PRIMITIVES[int(a[0])], int(a[1]), int(a[2]), int(a[3])) for a in z["actions"]
            ]
            store.rewards = [float(r) for r in z["rewards"]]
            store.terminal = [bool(x) for x in z["terminal"]]
            store.replay.load(list(z["priorities"]))
        return store
