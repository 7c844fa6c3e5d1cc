"""The campaign engine: runs seeded trial specs on worker processes (or a Ray cluster), each
under a watchdog, with a progress line; a system supplies the runner and its success count.
"""

from __future__ import annotations

import math
import multiprocessing
import os
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any, TextIO

from tqdm import tqdm

from scoopcell.app.campaigns.ray_cluster import ray_session


class TrialTimeout(Exception):
    """A trial ran past its wall-clock limit (a hang is recorded, not waited on forever)."""


class _Watchdog:
    """SIGALRM-based wall-clock limit for the trial running in this (main) thread."""

    def __init__(self, limit_s: float) -> None:
        import signal
        import threading

        self._armed = threading.current_thread() is threading.main_thread() and hasattr(signal, "SIGALRM")
        if self._armed:

            def fire(signum: int, frame: Any) -> None:
                raise TrialTimeout(f"trial exceeded {limit_s:.0f} s of wall time")

            signal.signal(signal.SIGALRM, fire)
            signal.alarm(max(int(limit_s), 1))

    def cancel(self) -> None:
        if self._armed:
            import signal

            signal.alarm(0)


def run_campaign(
    specs: list[Any],
    workers: int,
    progress: Callable[[int, int, int, float], None] | None = None,
    ray_address: str | None = None,
    ray_temp_dir: Path | None = None,
    *,
    runner: Callable[[Any], Any],
    successes: Callable[[Any], int],
) -> list[Any]:
    """Run the trials (``runner(spec)``, a module-level function) on ``workers`` processes (1:
    in this process), or on a Ray cluster at ``ray_address`` (``local``: a private
    one-machine instance on 127.0.0.1), calling ``progress(done, total, successes, eta_s)``
    after each; results sorted by their ``index``."""
    results: list[Any] = []
    t0 = time.perf_counter()
    ok = 0

    def tick(r: Any) -> None:
        nonlocal ok
        results.append(r)
        ok += successes(r)
        if progress is not None:
            done = len(results)
            eta = (time.perf_counter() - t0) / done * (len(specs) - done)
            progress(done, len(specs), ok, eta)

    if ray_address is not None:
        for r in _ray_results(specs, ray_address, workers, ray_temp_dir, runner):
            tick(r)
    elif workers <= 1:
        for s in specs:
            tick(runner(s))
    else:
        ctx = multiprocessing.get_context("spawn")
        with ctx.Pool(workers) as pool:
            for r in pool.imap_unordered(runner, specs):
                tick(r)
    return sorted(results, key=lambda r: r.index)


def _ray_results(
    specs: list[Any], address: str, workers: int, temp_dir: Path | None, runner: Callable[[Any], Any]
) -> Iterator[Any]:
    """Trials as Ray tasks (``app.campaigns.ray_cluster``), yielded as they finish."""
    with ray_session(address, workers, temp_dir) as ray:
        remote = ray.remote(num_cpus=1)(runner)
        pending = [remote.remote(s) for s in specs]
        while pending:
            done, pending = ray.wait(pending, num_returns=1)
            yield ray.get(done[0])


def default_workers() -> int:
    """All cores."""
    return max(os.cpu_count() or 1, 1)


class TrialProgress:
    """The campaign's progress on stderr: a tqdm bar on a terminal, one plain line per finished
    trial otherwise (a log file gets no ``\\r`` lines). Called as ``progress(done, total,
    successes, eta_s)``; ``close`` ends the bar."""

    def __init__(self, stream: TextIO | None = None) -> None:
        self.stream = stream or sys.stderr
        self.interactive = self.stream.isatty()
        self._bar: tqdm | None = None

    def __call__(self, done: int, total: int, ok: int, eta_s: float) -> None:
        if not self.interactive:
            self.stream.write(f"trial {done}/{total} done, {ok} successes, {math.ceil(eta_s)} s left\n")
            self.stream.flush()
            return
        if self._bar is None:
            self._bar = tqdm(total=total, file=self.stream, unit="trial", dynamic_ncols=True)
        self._bar.update(done - self._bar.n)
        self._bar.set_postfix(successes=ok)
        if done == total:
            self.close()

    def close(self) -> None:
        """End the bar (a no-op for plain lines)."""
        if self._bar is not None:
            self._bar.close()
            self._bar = None


@dataclass(frozen=True)
class CampaignOptions:
    """What the command line may change in a trials file: its cell, items or objects file
    (paths from the working directory), which of the objects, its seed and the trials per
    condition (≥ 1). A system refuses an option it has no use for."""

    cell: str | None = None
    items: str | None = None
    seed: int | None = None
    trials_per_condition: int | None = None
    objects: str | None = None
    object_names: tuple[str, ...] | None = None


@dataclass(frozen=True)
class Campaign:
    """What the engine needs of one system's campaigns: ``load`` a trials file with the
    options (ConfigError naming file and field), ``plan`` its trial specs, ``run_trial`` one
    spec in a worker (module level, so it pickles), ``successes`` of a result (for the
    progress line), ``summarise`` the results and ``write_outputs`` (results.json, .csv, .md,
    plots) into the campaign's folder; ``describe`` names the campaign in one line."""

    kind: str
    load: Callable[[Path, CampaignOptions], Any]
    plan: Callable[[Any, Path, int | None], list[Any]]
    run_trial: Callable[[Any], Any]
    successes: Callable[[Any], int]
    summarise: Callable[[list[Any], Any], dict[str, Any]]
    write_outputs: Callable[[Path, dict[str, Any], list[Any], Any], None]
    describe: Callable[[Any, int], str]


def with_options(cfg: Any, options: CampaignOptions) -> Any:
    """A trials config (a pydantic model with ``seed`` and ``trials_per_condition``) with the
    command line's seed and trials per condition, where given."""
    upd: dict[str, Any] = {}
    if options.seed is not None:
        upd["seed"] = options.seed
    if options.trials_per_condition is not None:
        upd["trials_per_condition"] = options.trials_per_condition
    return cfg.model_copy(update=upd)


def with_object_options(cfg: Any, path: Path, options: CampaignOptions) -> Any:
    """A trials config (``objects_file`` relative to its file ``path``, ``objects``, and a
    ``cell`` where it has one) with the command line's cell, objects file and object names:
    all of the file's objects where none are named; ConfigError naming the field for an
    object the file does not hold."""
    from scoopcell.app.config.objects import load_object_set, pick_objects

    if options.cell:
        cfg = cfg.model_copy(update={"cell": str(Path(options.cell).resolve())})
    if options.objects:
        cfg = cfg.model_copy(update={"objects_file": str(Path(options.objects).resolve()), "objects": None})
    objects = load_object_set((path.parent / cfg.objects_file).resolve())
    names = pick_objects(
        objects, list(options.object_names) if options.object_names else cfg.objects, f"{path}: field objects"
    )
    return cfg.model_copy(update={"objects": names})


def crashed(results: list[Any]) -> list[Any]:
    """The results whose trial raised (their ``error`` is set): the campaign did not run whole."""
    return [r for r in results if getattr(r, "error", None)]
