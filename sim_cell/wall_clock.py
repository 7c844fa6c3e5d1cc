"""Pacing simulated time to the wall clock (``scoopcell sim --realtime``)."""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass, field


@dataclass
class WallClockPacer:
    """Keeps simulated time from running ahead of ``factor`` × the wall clock.

    ``after_step(sim_time_s)`` sleeps until the wall clock has caught up with the simulated time
    (scaled: 0.5 is slow motion, 2.0 twice as fast). The world steps only while something moves,
    so between motions the wall clock runs on alone: when it is more than ``resync_s`` ahead (an
    idle cell, or a step slower than real time), the pacer takes the present as its new origin
    instead of letting the simulation race to catch up.
    """

    factor: float = 1.0
    resync_s: float = 0.1
    clock: Callable[[], float] = time.monotonic
    sleep: Callable[[float], None] = time.sleep
    _origin: tuple[float, float] | None = field(default=None, init=False)  # (wall s, sim s)

    def __post_init__(self) -> None:
        if not self.factor > 0:
            raise ValueError(f"a real-time factor must be > 0 (got {self.factor})")

    def after_step(self, sim_time_s: float) -> None:
        """Wait, if need be, so that ``sim_time_s`` is not ahead of the scaled wall clock."""
        now = self.clock()
        if self._origin is None:
            self._origin = (now, sim_time_s)
            return
        wall0, sim0 = self._origin
        due = wall0 + (sim_time_s - sim0) / self.factor
        if due > now:
            self.sleep(due - now)
        elif now - due > self.resync_s:
            self._origin = (now, sim_time_s)
