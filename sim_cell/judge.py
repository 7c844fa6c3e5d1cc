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
    """Judge how ``item`` is held right now, from the contact points of the last physics step
    (the judge never steps the world: looking must not change the outcome)."""
    bc = world.bc
    mass = float(bc.getDynamicsInfo(item.body, -1)[0])
    up = side = 0.0
    touching_robot = touching_other = 0
    food = {it.body for it in world.items_in_world}
    for c in bc.getContactPoints(bodyA=item.body):
        other, n_on_b, f = c[2], np.asarray(c[7]), float(c[9])
        # c[7] is the normal on B pointing toward A: the push of B on the item is along it.
        if other == world.robot or other in food:
            touching_robot += 1 if other == world.robot or _held_by_chain(world, other) else 0
            up += max(float(n_on_b[2]), 0.0) * f
            side += float(np.linalg.norm(n_on_b[:2])) * f
        elif f > 1e-4:
            touching_other += 1
    weight = mass * gravity_m_s2
    held = touching_robot > 0 and touching_other == 0
    on_scoops = held and up >= 0.6 * weight and side <= 2.0 * weight
    return HoldReport(held, on_scoops, round(up, 4), round(side, 4), round(weight, 4))


@dataclass
class SqueezeMonitor:
    """Records, per watched item, the largest squeeze by the robot (N): the total contact force
    between item and gripper, low-pass filtered with ``time_constant_s`` every control period.
    Food is damaged by pressure that lasts, not by the one-step force spikes a rigid-contact
    solver produces when a plate touches down; the filter keeps the first and drops the second."""

    world: SimWorld
    items: list[SpawnedItem]
    time_constant_s: float = 0.05
    peak_force_n: dict[str, float] = field(default_factory=dict)
    _filtered: dict[str, float] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for it in self.items:
            self.peak_force_n.setdefault(it.name, 0.0)
            self._filtered[it.name] = 0.0
        period = self.world.cell.sim.control_period_s
        self._alpha = min(1.0, period / self.time_constant_s)
        self.world.add_step_hook(self._sample, period_s=period)

    def _sample(self) -> None:
        bc, robot = self.world.bc, self.world.robot
        for it in self.items:
            total = 0.0
            for c in bc.getContactPoints(bodyA=it.body, bodyB=robot):
                total += float(c[9])
            f = self._filtered[it.name] + self._alpha * (total - self._filtered[it.name])
            self._filtered[it.name] = f
            if f > self.peak_force_n[it.name]:
                self.peak_force_n[it.name] = f


def _held_by_chain(world: SimWorld, body: int) -> bool:
    """True when food body ``body`` touches the robot itself (one link of a pile)."""
    return bool(world.bc.getContactPoints(bodyA=body, bodyB=world.robot))
