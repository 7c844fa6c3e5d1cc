"""Seeded scene set-up and physical judgement of where items ended up."""

from __future__ import annotations

import math

import numpy as np

from planners.cell_spec import ContainerSpec
from sim_cell.world import SimWorld, SpawnedItem


def place_free_item(
    world: SimWorld,
    container: ContainerSpec,
    item_name: str,
    rng: np.random.Generator,
    free_half_extent_m: tuple[float, float],
) -> SpawnedItem:
    """Spawn one item at a seeded position within ``free_half_extent_m`` (x, y) of the
    container's floor centre, with a seeded yaw, and let it settle."""
    cx, cy, cz = container.pose.xyz_m
    hx, hy = free_half_extent_m
    x = cx + float(rng.uniform(-hx, hx))
    y = cy + float(rng.uniform(-hy, hy))
    yaw = float(rng.uniform(-math.pi, math.pi))
    item = world.spawn(item_name, (x, y), cz, yaw)
    world.advance(0.3)
    return item


def item_in_container(world: SimWorld, item: SpawnedItem, container: ContainerSpec) -> bool:
    """True when the item's centre lies inside the container's inner volume (floor to rim)."""
    p = world.item_position(item)
    c = np.asarray(container.pose.xyz_m)
    d = p - c
    if not (-0.002 <= d[2] <= container.wall_height_m + 0.01):
        return False
    if container.kind == "box":
        sx, sy = container.inner_size_m or (0.0, 0.0)
        return bool(abs(d[0]) <= sx / 2 and abs(d[1]) <= sy / 2)
    r0 = (container.inner_diameter_m or 0.0) / 2
    r1 = (container.top_diameter_m or container.inner_diameter_m or 0.0) / 2
    r_at = r0 + (r1 - r0) * min(max(d[2] / container.wall_height_m, 0.0), 1.0)
    return bool(math.hypot(d[0], d[1]) <= r_at)


def item_is_resting(world: SimWorld, item: SpawnedItem, speed_tol_m_s: float = 0.01) -> bool:
    """True when the item has (almost) stopped moving."""
    v, _ = world.bc.getBaseVelocity(item.body)
    return float(np.linalg.norm(v)) < speed_tol_m_s
