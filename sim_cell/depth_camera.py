"""A simulated fixed RGB-D camera as a DepthCamera backend: colour, depth (m) and intrinsics."""

from __future__ import annotations

import numpy as np
import pybullet

from scoopcell.devices.interfaces import CameraIntrinsics, RgbdFrame
from scoopcell.planners.specs import DepthCameraSpec
from scoopcell.sim_cell.physics_world import PhysicsWorld, pinhole_projection


class SimDepthCamera:
    """The fixed RGB-D camera over the table: renders colour and depth (PyBullet's CPU
    renderer), depth linearised from the z-buffer plus seeded Gaussian noise."""

    def __init__(self, world: PhysicsWorld, spec: DepthCameraSpec, seed: int = 0) -> None:
        self.world = world
        self.spec = spec
        self._rng = np.random.default_rng(seed)
        self._seq = 0
        self._intr, self._proj = pinhole_projection(
            world.bc, spec.width_px, spec.height_px, spec.hfov_rad, spec.near_m, spec.far_m
        )
        self._view = world.bc.computeViewMatrix(list(spec.eye_m), list(spec.target_m), list(spec.up))
        self._T = self._pose()

    def reseed(self, seed: int) -> None:
        """Restart the depth noise's random stream from ``seed``."""
        self._rng = np.random.default_rng(seed)

    def _pose(self) -> np.ndarray:
        eye, target, up = (
            np.asarray(v, dtype=float) for v in (self.spec.eye_m, self.spec.target_m, self.spec.up)
        )
        z = target - eye
        z /= np.linalg.norm(z)
        x = np.cross(z, up)
        if np.linalg.norm(x) < 1e-9:
            raise ValueError("depth camera: up is parallel to the viewing direction")
        x /= np.linalg.norm(x)
        y = np.cross(z, x)
        T = np.eye(4)
        T[:3, :3] = np.stack([x, y, z], 1)
        T[:3, 3] = eye
        return T

    def intrinsics(self) -> CameraIntrinsics:
        """Pinhole intrinsics of the rendered images."""
        return self._intr

    def read_rgbd(self) -> RgbdFrame:
        """Render and return a new colour + depth frame."""
        w, h = self.spec.width_px, self.spec.height_px
        with self.world.lock:
            _, _, rgba, zbuf, _ = self.world.bc.getCameraImage(
                w,
                h,
                self._view,
                self._proj,
                renderer=pybullet.ER_TINY_RENDERER,
                flags=pybullet.ER_NO_SEGMENTATION_MASK,
            )
            stamp = self.world.time_s
        img = np.asarray(rgba, dtype=np.uint8).reshape(h, w, 4)
        bgr = np.ascontiguousarray(img[:, :, [2, 1, 0]])
        zb = np.asarray(zbuf, dtype=float).reshape(h, w)
        n, f = self.spec.near_m, self.spec.far_m
        depth = f * n / (f - (f - n) * zb)
        if self.spec.depth_noise_m > 0:
            depth = depth + self._rng.normal(0.0, self.spec.depth_noise_m, depth.shape)
        depth = np.where(zb >= 1.0, 0.0, depth).astype(np.float32)
        self._seq += 1
        return RgbdFrame(bgr, depth, self._T.copy(), self._intr, stamp, self._seq)

    def health(self) -> str | None:
        """A rendered camera never goes stale."""
        return None
