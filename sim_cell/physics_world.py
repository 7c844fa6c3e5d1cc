"""The clock and stepping of a PyBullet world, shared by every simulated cell.

A world owns its physics client (no module-level pybullet state) and its clock. It advances
only when asked: device backends step it while a motion runs, so a run goes as fast as the CPU
allows and never waits on the wall clock. Controllers (an arm's trajectory streamer, a
gripper's springs) are step hooks that run before physics steps at their own rates.
"""

from __future__ import annotations

import contextlib
import math
import threading
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Protocol

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from scoopcell.devices.interfaces import CameraIntrinsics
from scoopcell.planners.specs import Pose, SimSpec
from scoopcell.sim_cell.quiet_stdout import c_stdout_to_stderr
from scoopcell.sim_cell.wall_clock import WallClockPacer

StepHook = Callable[[], None]


class ArmIndices(Protocol):
    """The PyBullet indices every arm backend needs: the arm's joints, their torque limits
    (N·m) and the fixed joint between flange and gripper (the wrist F/T sensor)."""

    @property
    def arm_joints(self) -> tuple[int, ...]: ...
    @property
    def arm_max_force_nm(self) -> tuple[float, ...]: ...
    @property
    def flange_joint(self) -> int: ...


@dataclass(frozen=True)
class BodyNames:
    """A multibody's joint and link indices by name, and each joint's torque limit (N·m)."""

    joints: dict[str, int]
    links: dict[str, int]
    max_force_nm: dict[str, float]


def body_names(bc: BulletClient, body: int) -> BodyNames:
    """Index a loaded URDF's joints and links by name."""
    joints: dict[str, int] = {}
    links: dict[str, int] = {}
    limits: dict[str, float] = {}
    for j in range(bc.getNumJoints(body)):
        info = bc.getJointInfo(body, j)
        joints[info[1].decode()] = j
        links[info[12].decode()] = j
        limits[info[1].decode()] = float(info[10])
    return BodyNames(joints, links, limits)


def load_fixed_robot(bc: BulletClient, urdf: Path, base_pose: Pose) -> int:
    """Load an arm-with-gripper URDF with its base fixed at ``base_pose`` (inertias as written)."""
    return bc.loadURDF(
        str(urdf),
        basePosition=list(base_pose.xyz_m),
        baseOrientation=base_pose.quaternion_xyzw(),
        useFixedBase=True,
        flags=pybullet.URDF_USE_INERTIA_FROM_FILE,
    )


def pinhole_projection(
    bc: BulletClient, width_px: int, height_px: int, hfov_rad: float, near_m: float, far_m: float
) -> tuple[CameraIntrinsics, list[float]]:
    """The intrinsics of a square-pixel pinhole camera and the matching OpenGL projection
    matrix for PyBullet's renderer."""
    f = (width_px / 2.0) / math.tan(hfov_rad / 2.0)
    intr = CameraIntrinsics(width_px, height_px, f, f, width_px / 2.0, height_px / 2.0)
    vfov_deg = math.degrees(2.0 * math.atan((height_px / 2.0) / f))
    return intr, bc.computeProjectionMatrixFOV(vfov_deg, width_px / height_px, near_m, far_m)


@dataclass
class _Hook:
    fn: StepHook
    period_s: float
    next_due_s: float = 0.0


class PhysicsWorld:
    """A seeded PyBullet client with a simulated clock, step hooks and a fine contact step.

    Subclasses build the scene and set ``robot`` (the arm-with-gripper body) and ``idx``.
    """

    robot: int
    idx: ArmIndices

    def __init__(self, sim: SimSpec, seed: int = 0, gui: bool = False) -> None:
        self.rng = np.random.default_rng(seed)
        with c_stdout_to_stderr():
            self.bc = BulletClient(connection_mode=pybullet.GUI if gui else pybullet.DIRECT)
        bc = self.bc
        bc.resetSimulation()
        bc.setPhysicsEngineParameter(
            fixedTimeStep=sim.time_step_s,
            numSolverIterations=sim.solver_iterations,
            numSubSteps=0,
            deterministicOverlappingPairs=1,
        )
        bc.setGravity(0.0, 0.0, sim.gravity_m_s2)
        self.control_period_s = sim.control_period_s  # the rate of every simulated controller
        self.coarse_dt_s = sim.time_step_s
        self.fine_dt_s = min(sim.contact_time_step_s, sim.time_step_s)
        self.dt_s = self.coarse_dt_s
        self.time_s = 0.0
        self._hooks: list[_Hook] = []
        self._fine_requests: set[str] = set()
        # Served over zenoh, a motion steps the world on one thread while state is read on
        # others: each step and each read holds this lock.
        self.lock = threading.RLock()
        self._step_physics = bc.stepSimulation  # bound once: BulletClient builds a partial per lookup
        self._pacer: WallClockPacer | None = None

    def set_arm_joints(self, q_rad: np.ndarray) -> None:
        """Put the arm at ``q_rad`` at once, held there by its joints' position motors (at
        their torque limits) until a trajectory is streamed, the wrist F/T joint sensing."""
        bc, idx = self.bc, self.idx
        for j, qi in zip(idx.arm_joints, q_rad, strict=True):
            bc.resetJointState(self.robot, j, float(qi))
        bc.setJointMotorControlArray(
            self.robot,
            list(idx.arm_joints),
            pybullet.POSITION_CONTROL,
            targetPositions=[float(v) for v in q_rad],
            forces=list(idx.arm_max_force_nm),
        )
        bc.enableJointForceTorqueSensor(self.robot, idx.flange_joint, True)

    def pace_to_wall_clock(self, factor: float | None) -> None:
        """Pace simulated time to ``factor`` × the wall clock from now on (None: as fast as the
        CPU allows, the default)."""
        self._pacer = WallClockPacer(factor) if factor is not None else None

    def add_step_hook(self, hook: StepHook, period_s: float | None = None) -> None:
        """Run ``hook`` before every physics step, or at most once per ``period_s`` of simulated
        time (a controller's rate)."""
        self._hooks.append(_Hook(hook, period_s or 0.0))

    def request_fine_steps(self, owner: str, fine: bool) -> None:
        """Ask for (or release) the fine contact time step; fine while anyone asks."""
        if fine:
            self._fine_requests.add(owner)
        else:
            self._fine_requests.discard(owner)
        dt = self.fine_dt_s if self._fine_requests else self.coarse_dt_s
        if dt != self.dt_s:
            self.dt_s = dt
            self.bc.setPhysicsEngineParameter(fixedTimeStep=dt)

    def step(self, n: int = 1) -> None:
        """Advance the physics by ``n`` steps of the current ``dt_s``."""
        eps = 1e-9
        for _ in range(n):
            with self.lock:
                t = self.time_s
                for h in self._hooks:
                    if t + eps >= h.next_due_s:
                        h.fn()
                        h.next_due_s = t + h.period_s if h.period_s > 0 else 0.0
                self._step_physics()
                self.time_s = t + self.dt_s
            if self._pacer is not None:  # sleeps outside the lock: state stays readable
                self._pacer.after_step(self.time_s)

    def advance(self, duration_s: float) -> None:
        """Advance the physics by ``duration_s`` simulated seconds (nothing commanded changes)."""
        self.step(max(math.ceil(duration_s / self.dt_s), 0))

    def run_until(self, done: Callable[[], bool], timeout_s: float) -> bool:
        """Step until ``done()`` is true (True) or ``timeout_s`` simulated seconds pass (False)."""
        t_end = self.time_s + timeout_s
        while self.time_s < t_end:
            if done():
                return True
            self.step()
        return done()

    def close(self) -> None:
        """Disconnect the physics client."""
        with contextlib.suppress(pybullet.error):
            self.bc.disconnect()
