"""Physical judgement of a grasp in the simulated cell: is an item held by the gripper, and
how — resting on the scoops or pinched between edges — and was it squeezed too hard.

Everything comes from PyBullet's contact points between the item and the robot body (the
gripper's links), never from where the controller thinks the item is.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from sim_cell.world import SimWorld, SpawnedItem


@dataclass(frozen=True)
class HoldReport:
    """How the gripper holds an item now: the total upward (supporting) and sideways contact
    force on it (N), its weight (N), and the verdicts: ``held`` (touching the gripper and off
    every other surface), ``on_scoops`` (most of its weight on upward-facing contacts, little
    sideways squeeze) — else it is pinched. Other food items count as support: a pile on
    the scoops is held as a whole."""

    held: bool
    on_scoops: bool
    up_force_n: float
    side_force_n: float
    weight_n: float


def hold_report(world: SimWorld, item: SpawnedItem, gravity_m_s2: float = 9.81) -> HoldReport:
    """Judge how ``item`` is held right now (average over a few steps to smooth contact noise)."""
    bc = world.bc
    mass = float(bc.getDynamicsInfo(item.body, -1)[0])
    up = side = 0.0
    touching_robot = touching_other = 0
    samples = 4
    food = {it.body for it in world.items_in_world}
    for _ in range(samples):
        for c in bc.getContactPoints(bodyA=item.body):
            other, n_on_b, f = c[2], np.asarray(c[7]), float(c[9])
            # c[7] is the normal on B pointing toward A: the push of B on the item is along it.
            if other == world.robot or other in food:
                touching_robot += 1 if other == world.robot or _held_by_chain(world, other) else 0
                up += max(float(n_on_b[2]), 0.0) * f
                side += float(np.linalg.norm(n_on_b[:2])) * f
            elif f > 1e-4:
                touching_other += 1
        world.step()
    up /= samples
    side /= samples
    weight = mass * gravity_m_s2
    held = touching_robot > 0 and touching_other == 0
    on_scoops = held and up >= 0.6 * weight and side <= 2.0 * weight
    return HoldReport(held, on_scoops, round(up, 4), round(side, 4), round(weight, 4))


@dataclass
class SqueezeMonitor:
    """Records the largest contact force between each watched item and the robot (N), every
    control period, so a grasp that crushed food is counted as damage."""

    world: SimWorld
    items: list[SpawnedItem]
    peak_force_n: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for it in self.items:
            self.peak_force_n.setdefault(it.name, 0.0)
        self.world.add_step_hook(self._sample, period_s=self.world.cell.sim.control_period_s)

    def _sample(self) -> None:
        bc, robot = self.world.bc, self.world.robot
        for it in self.items:
            total = 0.0
            for c in bc.getContactPoints(bodyA=it.body, bodyB=robot):
                total += float(c[9])
            if total > self.peak_force_n[it.name]:
                self.peak_force_n[it.name] = total


def _held_by_chain(world: SimWorld, body: int) -> bool:
    """True when food body ``body`` touches the robot itself (one link of a pile)."""
    return bool(world.bc.getContactPoints(bodyA=body, bodyB=world.robot))
