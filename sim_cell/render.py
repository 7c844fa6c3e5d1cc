"""Pictures of a simulated world: PyBullet's CPU renderer (ER_TINY_RENDERER, no display, no
GPU) from a camera orbiting a target, framed on the whole scene or on the gripper."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pybullet

from scoopcell.sim_cell.physics_world import PhysicsWorld


@dataclass(frozen=True)
class View:
    """A camera orbiting ``target_m`` (world frame) at ``distance_m``: ``yaw_deg`` about the world
    z axis (0: looking along +y), ``pitch_deg`` below the horizon when negative."""

    target_m: tuple[float, float, float]
    distance_m: float
    yaw_deg: float = 50.0
    pitch_deg: float = -30.0
    fov_deg: float = 45.0


def _union(boxes: list[tuple[np.ndarray, np.ndarray]]) -> tuple[np.ndarray, np.ndarray]:
    lo = np.min([b[0] for b in boxes], axis=0)
    hi = np.max([b[1] for b in boxes], axis=0)
    return lo, hi


def _framing(
    lo: np.ndarray, hi: np.ndarray, yaw_deg: float, pitch_deg: float, fov_deg: float, margin: float
) -> View:
    """A view of the box [lo, hi] (m, world frame): ``margin`` 1 puts the box's bounding sphere
    just inside the field of view (the box itself then fills less of it)."""
    centre = (lo + hi) / 2.0
    radius = float(np.linalg.norm(hi - lo)) / 2.0
    distance = radius / np.tan(np.radians(fov_deg) / 2.0) * margin
    return View(tuple(float(v) for v in centre), distance, yaw_deg, pitch_deg, fov_deg)  # type: ignore[arg-type]


def _solid(lo: np.ndarray, hi: np.ndarray) -> bool:
    """A link with a shape (frames such as a TCP have an empty box)."""
    return bool(np.any(hi - lo > 1e-3))


def scene_view(
    world: PhysicsWorld, yaw_deg: float = 50.0, pitch_deg: float = -30.0, fov_deg: float = 45.0
) -> View:
    """A view of the cell: every body but those wider than ``1.2 m`` (the table or floor under
    it, which the picture shows around the cell)."""
    bc = world.bc
    boxes = []
    for k in range(bc.getNumBodies()):
        body = bc.getBodyUniqueId(k)
        for link in range(-1, bc.getNumJoints(body)):
            lo, hi = (np.asarray(v) for v in bc.getAABB(body, link))
            if _solid(lo, hi) and np.all((hi - lo)[:2] < 1.2):
                boxes.append((lo, hi))
    lo, hi = _union(boxes)
    return _framing(lo, hi, yaw_deg, pitch_deg, fov_deg, margin=0.95)


def gripper_view(
    world: PhysicsWorld, yaw_deg: float = 50.0, pitch_deg: float = -20.0, fov_deg: float = 45.0
) -> View:
    """A close view of the robot's links beyond its flange (the gripper)."""
    bc = world.bc
    first = world.idx.flange_joint  # the link of the flange joint is the first of the gripper
    boxes = []
    for link in range(first, bc.getNumJoints(world.robot)):
        lo, hi = (np.asarray(v) for v in bc.getAABB(world.robot, link))
        if _solid(lo, hi) and bc.getJointInfo(world.robot, link)[16] >= first - 1:  # under the flange
            boxes.append((lo, hi))
    lo, hi = _union(boxes)
    return _framing(lo, hi, yaw_deg, pitch_deg, fov_deg, margin=1.5)


def render(world: PhysicsWorld, view: View, width_px: int = 1024, height_px: int = 768) -> np.ndarray:
    """An RGB picture (height × width × 3, uint8) of the world from ``view``, with shadows."""
    bc = world.bc
    with world.lock:
        view_m = bc.computeViewMatrixFromYawPitchRoll(
            list(view.target_m), view.distance_m, view.yaw_deg, view.pitch_deg, 0.0, 2
        )
        proj = bc.computeProjectionMatrixFOV(view.fov_deg, width_px / height_px, 0.01, 20.0)
        _, _, rgba, _, _ = bc.getCameraImage(
            width_px,
            height_px,
            view_m,
            proj,
            shadow=1,
            lightDirection=[0.6, 0.4, 1.0],
            renderer=pybullet.ER_TINY_RENDERER,
        )
    return np.asarray(rgba, dtype=np.uint8).reshape(height_px, width_px, 4)[:, :, :3].copy()
