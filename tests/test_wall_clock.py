"""Pacing the simulation to the wall clock: sim time never ahead of factor × wall time, and an
idle spell does not make the simulation race afterwards."""

from __future__ import annotations

import time

import pytest

from scoopcell.sim_cell.wall_clock import WallClockPacer


class FakeClock:
    def __init__(self) -> None:
        self.now_s = 100.0

    def __call__(self) -> float:
        return self.now_s

    def sleep(self, dt_s: float) -> None:
        self.now_s += dt_s


@pytest.mark.parametrize("factor", [0.5, 1.0, 2.0])
def test_simulated_time_keeps_to_the_scaled_wall_clock(factor: float) -> None:
    clock = FakeClock()
    pacer = WallClockPacer(factor, clock=clock, sleep=clock.sleep)
    start = clock.now_s
    for k in range(1, 1001):
        pacer.after_step(k * 0.002)  # 2 s of simulated time in 2 ms steps
    assert clock.now_s - start == pytest.approx((2.0 - 0.002) / factor, rel=1e-6)


def test_an_idle_cell_does_not_race_to_catch_up() -> None:
    clock = FakeClock()
    pacer = WallClockPacer(1.0, clock=clock, sleep=clock.sleep)
    pacer.after_step(0.0)
    pacer.after_step(0.5)  # a motion: half a second
    clock.now_s += 30.0  # the cell waits for a command for 30 s; the world does not step
    before = clock.now_s
    for k in range(1, 101):
        pacer.after_step(0.5 + k * 0.01)  # the next motion, 1 s
    assert clock.now_s - before == pytest.approx(1.0 - 0.01, abs=0.011)


def test_a_world_paced_to_the_clock_steps_no_faster_than_it() -> None:
    from scoopcell.planners.specs import SimSpec
    from scoopcell.sim_cell.physics_world import PhysicsWorld

    world = PhysicsWorld(SimSpec())
    try:
        world.advance(0.05)
        world.pace_to_wall_clock(2.0)
        t0 = time.monotonic()
        world.advance(0.4)  # 0.4 s of simulated time at 2×: at least 0.2 s of wall time
        assert time.monotonic() - t0 >= 0.19
        world.pace_to_wall_clock(None)
        t0 = time.monotonic()
        world.advance(0.4)
        assert time.monotonic() - t0 < 0.19  # an empty world steps far faster than that alone
    finally:
        world.close()


def test_a_factor_must_be_positive() -> None:
    with pytest.raises(ValueError, match="> 0"):
        WallClockPacer(0.0)
