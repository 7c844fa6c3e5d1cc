"""The physics judge of a pick: held means in the hand and on nothing else — also for an item
that is, this very step, airborne inside the closed scoops."""

from __future__ import annotations

import numpy as np

from scoopcell.sim_cell.tray.cell import SimCell
from scoopcell.sim_cell.tray.judge import hold_report


def _put(sim: SimCell, body: int, T_world_tcp: np.ndarray, offset_tcp_m: tuple[float, float, float]) -> None:
    p = T_world_tcp[:3, :3] @ np.asarray(offset_tcp_m) + T_world_tcp[:3, 3]
    sim.world.bc.resetBasePositionAndOrientation(body, p.tolist(), [0.0, 0.0, 0.0, 1.0])
    sim.world.bc.performCollisionDetection()


def test_an_item_bouncing_inside_the_closed_scoops_is_held_one_falling_beside_them_is_not(
    sim: SimCell,
) -> None:
    world = sim.world
    item = world.spawn("meatball", (0.5, 0.15), 0.004, 0.0)  # on the plate, away from the arm
    assert not hold_report(world, item).held  # resting on the plate: touching the plate only
    T = sim.arm.tcp_pose()  # home: the scoops closed, in free air
    # 2 cm above the closed plates, touching nothing: airborne in the hand.
    _put(sim, item.body, T, (0.01, 0.0, -0.035))
    assert world.bc.getContactPoints(bodyA=item.body) == ()
    r = hold_report(world, item)
    assert r.held and r.on_scoops
    # The same height, 12 cm to the side of the scoops: falling past them.
    _put(sim, item.body, T, (0.0, 0.12, -0.035))
    assert not hold_report(world, item).held
    # Below the plates (the TCP frame's z points down, out of them): dropped.
    _put(sim, item.body, T, (0.0, 0.0, 0.03))
    assert not hold_report(world, item).held
