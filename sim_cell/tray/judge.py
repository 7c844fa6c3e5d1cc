"""Physical judgement of a grasp in the simulated cell: is an item held by the gripper, and
how — resting on the scoops or pinched between edges — and was it squeezed too hard.

Everything comes from PyBullet's contact points between the item and the robot body (the
gripper's links), never from where the controller thinks the item is.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from scoopcell.sim_cell.tray.world import SimWorld, SpawnedItem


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
    (the judge never steps the world: looking must not change the outcome).

    Pinned on both sides: held — airborne inside the closed scoops, resting on them
    (tests/test_judge.py, tests/test_judges.py); not held — falling beside or below the scoops,
    resting on a plate (tests/test_judge.py); on the scoops versus pinched — a meatball resting
    on them, a sausage clamped across the seam (tests/test_judges.py)."""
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
    # Touching nothing at all this step, it is held when it is airborne inside the closed
    # scoops (bouncing on the plates as the arm moves), not when it is falling beside them.
    airborne_in_hand = touching_robot == 0 and touching_other == 0 and _inside_scoops(world, item)
    held = (touching_robot > 0 and touching_other == 0) or airborne_in_hand
    on_scoops = held and (airborne_in_hand or (up >= 0.6 * weight and side <= 2.0 * weight))
    return HoldReport(held, on_scoops, round(up, 4), round(side, 4), round(weight, 4))


def _inside_scoops(world: SimWorld, item: SpawnedItem) -> bool:
    """Whether the item's centre lies within the closed scoops' tray: over the two plates
    (their length along the closing axis, their width across it), below the top of their
    walls plus the item's own size (TCP frame; its z axis points down, out of the plates)."""
    g = world.cell.gripper
    state = world.bc.getLinkState(world.robot, world.idx.tcp_link, computeForwardKinematics=True)
    R = np.asarray(world.bc.getMatrixFromQuaternion(state[5])).reshape(3, 3)
    d = R.T @ (world.item_position(item) - np.asarray(state[4]))
    size = max(world.items.get(item.kind).footprint_m)
    return bool(
        abs(d[0]) <= g.scoop_depth_m
        and abs(d[1]) <= g.scoop_width_m / 2
        and -(g.wall_height_m + size) <= d[2] <= 0.0
    )


def squeeze_force_n(contact_forces_n: np.ndarray) -> float:
    """The load that compresses a body under the contact forces ``contact_forces_n`` (k × 3,
    N, any one frame): half of the forces' total magnitude plus half of their resultant's.
    Two scoops pinching with F from both sides squeeze it with F (a force gauge between them
    reads F), not 2F; one scoop pushing it into a wall, or lifting it, with F; k parallel
    pushes with their sum. Never below the largest single force, never above the total."""
    f = np.asarray(contact_forces_n, dtype=float).reshape(-1, 3)
    if len(f) == 0:
        return 0.0
    return 0.5 * float(np.linalg.norm(f, axis=1).sum() + np.linalg.norm(f.sum(axis=0)))


@dataclass
class SqueezeMonitor:
    """Records, per watched item, the largest squeeze by the robot (N): ``squeeze_force_n``
    of the item's normal contact forces with the gripper, low-pass filtered with
    ``time_constant_s`` every control period. Food is damaged by pressure that lasts, not by
    the one-step force spikes a rigid-contact solver produces when a plate touches down; the
    filter keeps the first and drops the second.

    Pinned on both sides by tests/test_judges.py: a meatball resting on the scoops for a second
    peaks at its weight (the forces are counted); one thrown against a scoop wall peaks far
    below its raw contact force (the filter); a sausage clamped between the scoops peaks at
    the clamping force, half the sum of the two scoops' forces."""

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
            contacts = bc.getContactPoints(bodyA=it.body, bodyB=robot)
            squeeze = (
                squeeze_force_n(np.array([np.asarray(c[7]) * c[9] for c in contacts])) if contacts else 0.0
            )
            f = self._filtered[it.name] + self._alpha * (squeeze - self._filtered[it.name])
            self._filtered[it.name] = f
            if f > self.peak_force_n[it.name]:
                self.peak_force_n[it.name] = f


def _held_by_chain(world: SimWorld, body: int) -> bool:
    """True when food body ``body`` touches the robot itself (one link of a pile)."""
    return bool(world.bc.getContactPoints(bodyA=body, bodyB=world.robot))
