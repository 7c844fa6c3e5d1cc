"""Seeded scene set-up and physical judgement of where items ended up."""

from __future__ import annotations

import math

import numpy as np

from scoopcell.planners.grippers.dsg import DoubleScoopGripperSpec
from scoopcell.planners.specs import ContainerSpec
from scoopcell.planners.tray.cell_spec import ItemSpec
from scoopcell.sim_cell.tray.world import SimWorld, SpawnedItem

PickCondition = str  # "free_n1" | "constrained_n1" | "target_n1" | "free_n3"


def item_in_container(world: SimWorld, item: SpawnedItem, container: ContainerSpec) -> bool:
    """True when the item's centre lies inside the container's inner volume (floor to rim).

    Pinned on both sides by tests/test_judges.py: a meatball on the plate's floor is in it; one
    on the plate's rim, or on the table beside it, is not."""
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


def free_zone_m(
    container: ContainerSpec, gripper: DoubleScoopGripperSpec, item: ItemSpec
) -> tuple[float, float]:
    """Half extents (x, y) around a box container's floor centre where a top grasp clears the walls.

    The scoops close along the container's long side. A round item may lie anywhere the open
    fingers fit in that orientation; an elongated one sets the gripper's yaw itself, so it
    must lie where the open gripper fits in any yaw.
    """
    sx, sy = container.inner_size_m or (0.0, 0.0)
    long_m, short_m = max(sx, sy), min(sx, sy)
    open_rad = gripper.open_angle_for_width(item.footprint_m[1] + 0.035)
    reach_along = (
        gripper.pivot_offset_m
        + (gripper.scoop_depth_m + 0.001 - gripper.pivot_offset_m) * math.cos(open_rad)
        + gripper.finger_drop_m * math.sin(open_rad)
    )
    reach_across = gripper.scoop_width_m / 2 + 0.008
    margin = 0.01
    if item.footprint_m[0] > 1.5 * item.footprint_m[1]:
        r = max(short_m / 2 - math.hypot(reach_along, reach_across) - margin, 0.002)
        return (r / math.sqrt(2), r / math.sqrt(2))
    hx = max(long_m / 2 - reach_along - margin, 0.002)
    hy = max(short_m / 2 - reach_across - margin, 0.002)
    return (hx, hy) if sx >= sy else (hy, hx)


def _settle(world: SimWorld, duration_s: float = 0.4) -> None:
    world.advance(duration_s)


def _spawn_at(
    world: SimWorld, container: ContainerSpec, item: str, local_xy_m: np.ndarray, yaw_rad: float
) -> SpawnedItem:
    cx, cy, cz = container.pose.xyz_m
    return world.spawn(item, (cx + float(local_xy_m[0]), cy + float(local_xy_m[1])), cz, yaw_rad)


def spawn_pick_condition(
    world: SimWorld,
    container: ContainerSpec,
    item_name: str,
    condition: PickCondition,
    rng: np.random.Generator,
    gripper: DoubleScoopGripperSpec,
) -> list[SpawnedItem]:
    """Lay out a seeded scene of one of Table 8.1's pick conditions in a box container and let
    it settle. Returns the items; for ``target_n1`` the first one is the target.

    - ``free_n1``: one item where a top grasp clears the walls;
    - ``constrained_n1``: one item 2–12 mm from a seeded wall, away from the corners, an
      elongated item lying along the wall;
    - ``target_n1``: the target in the free zone and two more of the same item 25–45 mm from
      it (closer than one scoop's width), at seeded bearings;
    - ``free_n3``: three items close together (2–8 mm apart) in the free zone.
    """
    spec = world.items.get(item_name)
    hx, hy = free_zone_m(container, gripper, spec)
    long_m, short_m = spec.footprint_m
    elongated = long_m > 1.5 * short_m
    sx, sy = container.inner_size_m or (0.0, 0.0)
    if condition == "free_n1":
        xy = np.array([rng.uniform(-hx, hx), rng.uniform(-hy, hy)])
        items = [_spawn_at(world, container, item_name, xy, float(rng.uniform(-math.pi, math.pi)))]
    elif condition == "constrained_n1":
        wall = int(rng.integers(4))  # +x, -x, +y, -y
        gap = float(rng.uniform(0.002, 0.012))
        along_half = (sy if wall < 2 else sx) / 2 - 0.06
        along = float(rng.uniform(-along_half, along_half))
        half_across = short_m / 2 if elongated else long_m / 2
        if wall < 2:
            sign = 1.0 if wall == 0 else -1.0
            xy = np.array([sign * (sx / 2 - gap - half_across), along])
            yaw = math.pi / 2
        else:
            sign = 1.0 if wall == 2 else -1.0
            xy = np.array([along, sign * (sy / 2 - gap - half_across)])
            yaw = 0.0
        yaw += float(rng.uniform(-0.15, 0.15)) if elongated else float(rng.uniform(-math.pi, math.pi))
        items = [_spawn_at(world, container, item_name, xy, yaw)]
    elif condition in ("target_n1", "free_n3"):
        target = condition == "target_n1"
        centre = np.array([rng.uniform(-hx, hx), rng.uniform(-hy, hy)]) * (0.5 if not target else 0.6)
        pts = [centre]
        yaws = [float(rng.uniform(-math.pi, math.pi))]
        if elongated:
            yaws = [float(rng.uniform(-math.pi, math.pi))] * 3
            yaws = [yaws[0] + float(rng.uniform(-0.1, 0.1)) for _ in range(3)]
        size = short_m if elongated else long_m
        base_angle = float(rng.uniform(-math.pi, math.pi))
        for k in range(2):
            gap = float(rng.uniform(0.025, 0.045)) if target else float(rng.uniform(0.002, 0.008))
            if elongated:
                # Side by side, across their long axes.
                across = np.array([-math.sin(yaws[0]), math.cos(yaws[0])])
                sign = -1.0 if k == 0 else 1.0
                pts.append(centre + sign * across * (size + gap))
            else:
                ang = base_angle + (k * 2.0 * math.pi / 3.0 if target else k * math.pi / 3.0)
                pts.append(centre + np.array([math.cos(ang), math.sin(ang)]) * (size + gap))
        lim = np.array([sx / 2 - size, sy / 2 - size])
        items = [
            _spawn_at(world, container, item_name, np.clip(p, -lim, lim), y)
            for p, y in zip(pts, yaws if elongated else yaws * 3, strict=False)
        ]
    else:
        raise ValueError(f"unknown pick condition {condition!r}")
    _settle(world)
    return items


def spawn_scattered(
    world: SimWorld,
    container: ContainerSpec,
    item_name: str,
    count: int,
    rng: np.random.Generator,
    min_gap_m: float = 0.03,
) -> list[SpawnedItem]:
    """Spawn ``count`` items at seeded, separate positions on a box container's floor (each at
    least ``min_gap_m`` from the others and 5 mm from the walls), seeded yaws; let them settle."""
    spec = world.items.get(item_name)
    long_m, _ = spec.footprint_m
    sx, sy = container.inner_size_m or (0.0, 0.0)
    lim = np.array([sx / 2 - long_m / 2 - 0.005, sy / 2 - long_m / 2 - 0.005])
    pts: list[np.ndarray] = []
    for _ in range(2000):
        if len(pts) == count:
            break
        p = rng.uniform(-lim, lim)
        if all(np.linalg.norm(p - q) >= long_m + min_gap_m for q in pts):
            pts.append(p)
    if len(pts) < count:
        raise ValueError(f"{count} {item_name} do not fit apart in {container.name}")
    items = [_spawn_at(world, container, item_name, p, float(rng.uniform(-math.pi, math.pi))) for p in pts]
    _settle(world)
    return items
