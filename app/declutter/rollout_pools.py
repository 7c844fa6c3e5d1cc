"""Where the training's rollout workers run: local processes (``ProcessRollouts``) or Ray
actors on one machine or a cluster (``RayRollouts``), behind one ``RolloutPool`` Protocol.
Each worker is one simulated cell with its own seed; the learner sends it the newest
weights with every request and gets one transition back."""

from __future__ import annotations

import contextlib
import multiprocessing as mp
from multiprocessing.connection import Connection, wait
from pathlib import Path
from typing import Any, Protocol

import numpy as np

from scoopcell.app.declutter.config import TrainConfig
from scoopcell.app.declutter.rollout import RolloutActor, rollout_worker


def worker_seed(cfg: TrainConfig, worker: int, first_step: int) -> int:
    """Worker ``worker``'s seed (a resumed run, ``first_step`` > 0, draws new scenes)."""
    return cfg.seed * 1000 + 7919 * worker + first_step


class RolloutPool(Protocol):
    """Rollout workers the learner asks for transitions."""

    size: int

    def submit(self, worker: int, weights: dict[str, Any], epsilon: float) -> None:
        """Ask worker ``worker`` for one transition acting with ``weights`` at ``epsilon``."""
        ...

    def next_result(self) -> tuple[int, str, Any]:
        """Wait for any submitted request: (worker, ``transition`` | ``error``, data)."""
        ...

    def close(self) -> None:
        """Stop the workers."""
        ...


class ProcessRollouts:
    """Workers as spawned local processes, one pipe each."""

    def __init__(self, cfg: TrainConfig, first_step: int) -> None:
        ctx = mp.get_context("spawn")
        self._procs: list[mp.process.BaseProcess] = []
        self._conns: list[Connection] = []
        for w in range(cfg.workers):
            parent, child = ctx.Pipe()
            p = ctx.Process(
                target=rollout_worker,
                args=(child, cfg.model_dump_json(), worker_seed(cfg, w, first_step)),
                daemon=True,
            )
            p.start()
            child.close()
            self._procs.append(p)
            self._conns.append(parent)
        self.size = len(self._conns)

    def submit(self, worker: int, weights: dict[str, Any], epsilon: float) -> None:
        """See ``RolloutPool``."""
        self._conns[worker].send(("act", weights, epsilon))

    def next_result(self) -> tuple[int, str, Any]:
        """See ``RolloutPool``."""
        ready = wait(self._conns)[0]
        assert isinstance(ready, Connection)
        kind, data = ready.recv()
        return self._conns.index(ready), kind, data

    def close(self) -> None:
        """See ``RolloutPool``."""
        for conn in self._conns:
            with contextlib.suppress(BrokenPipeError, OSError):
                conn.send(("stop",))
        for p, conn in zip(self._procs, self._conns, strict=True):
            p.join(timeout=10)
            if p.is_alive():
                p.terminate()
            conn.close()


class RayRollouts:
    """Workers as Ray actors (one CPU each) on ``address``: ``local`` starts a private
    instance on this machine, any other address joins that cluster (``app.campaigns.ray_cluster``)."""

    def __init__(self, cfg: TrainConfig, first_step: int, address: str, temp_dir: Path | None = None) -> None:
        from scoopcell.app.campaigns.ray_cluster import ray_session

        self._stack = contextlib.ExitStack()
        self._ray = self._stack.enter_context(ray_session(address, cfg.workers, temp_dir))
        try:
            actor = self._ray.remote(num_cpus=1)(RolloutActor)
            self._actors = [
                actor.remote(cfg.model_dump_json(), worker_seed(cfg, w, first_step))
                for w in range(cfg.workers)
            ]
        except BaseException:
            self._stack.close()
            raise
        self._pending: dict[Any, int] = {}
        self.size = len(self._actors)

    def submit(self, worker: int, weights: dict[str, Any], epsilon: float) -> None:
        """See ``RolloutPool``."""
        self._pending[self._actors[worker].act.remote(weights, epsilon)] = worker

    def next_result(self) -> tuple[int, str, Any]:
        """See ``RolloutPool``."""
        done, _ = self._ray.wait(list(self._pending), num_returns=1)
        worker = self._pending.pop(done[0])
        kind, data = self._ray.get(done[0])
        if kind == "transition":  # Ray hands arrays out read-only (zero-copy): the store keeps its own
            data = {k: v.copy() if isinstance(v, np.ndarray) else v for k, v in data.items()}
        return worker, kind, data

    def close(self) -> None:
        """See ``RolloutPool``."""
        for a in self._actors:
            with contextlib.suppress(Exception):
                self._ray.kill(a)
        self._stack.close()
