"""The simulated parallel-jaw gripper as a ``Gripper`` backend: one motor drives both finger
joints (position control with a force limit, so each finger stops on what it meets)."""

from __future__ import annotations

from typing import Protocol

import pybullet

from scoopcell.devices.command_checks import check_effort
from scoopcell.devices.errors import BadRequest
from scoopcell.devices.interfaces import GripperState
from scoopcell.planners.grippers.parallel_jaw import ParallelJawSpec
from scoopcell.sim_cell.physics_world import PhysicsWorld


class ParallelJawJointIndices(Protocol):
    """The gripper's two finger joints in the robot body."""

    @property
    def finger_joints(self) -> tuple[int, int]: ...


class SimParallelJaw:
    """The two fingers as position servos: ``open(opening_m)`` sets the gap between the inner
    faces, ``close(effort)`` drives both to the centre with ``effort`` × the grip force; the
    state reports the gap and the load (fraction of the grip force). ``wait`` steps the world
    until nothing moves."""

    def __init__(
        self,
        world: PhysicsWorld,
        spec: ParallelJawSpec,
        idx: ParallelJawJointIndices,
        wait_timeout_s: float = 1.5,
    ) -> None:
        self.world, self.spec = world, spec
        self._joints = list(idx.finger_joints)
        self._force_n = spec.grip_force_n
        self.wait_timeout_s = wait_timeout_s
        self.open(spec.max_opening_m, wait=False)

    def _drive(self, half_gap_m: float, force_n: float) -> None:
        with self.world.lock:
            for j in self._joints:
                self.world.bc.setJointMotorControl2(
                    self.world.robot,
                    j,
                    pybullet.POSITION_CONTROL,
                    targetPosition=half_gap_m,
                    force=force_n,
                    maxVelocity=self.spec.finger_speed_m_s,
                )

    def _wait(self) -> None:
        self.world.request_fine_steps("parallel_jaw", True)
        try:
            self.world.advance(0.05)
            self.world.run_until(lambda: not self.state().moving, self.wait_timeout_s)
        finally:
            self.world.request_fine_steps("parallel_jaw", False)

    def open(self, opening_m: float, wait: bool = True) -> GripperState:
        """Open the jaws to a gap of ``opening_m`` (0 … max opening)."""
        if not 0.0 <= opening_m <= self.spec.max_opening_m + 1e-9:
            raise BadRequest(f"opening {opening_m} m is outside 0..{self.spec.max_opening_m} m")
        self._drive(opening_m / 2, self.spec.grip_force_n)
        if wait:
            self._wait()
        return self.state()

    def close(self, effort: float = 1.0, wait: bool = True) -> GripperState:
        """Close both jaws toward the centre with at most ``effort`` × the grip force."""
        check_effort(effort)
        self._force_n = effort * self.spec.grip_force_n
        self._drive(0.0, self._force_n)
        if wait:
            self._wait()
        return self.state()

    def state(self) -> GripperState:
        """The gap (m), the load and whether the fingers move."""
        with self.world.lock:
            st = self.world.bc.getJointStates(self.world.robot, self._joints)
        gap = float(st[0][0] + st[1][0])
        return GripperState(
            motor_position_rad=(float(st[0][0]), float(st[1][0])),  # metres here: prismatic joints
            motor_load=tuple(abs(float(s[3])) / self.spec.grip_force_n for s in st),
            opening_m=gap,
            moving=any(abs(s[1]) > 1e-3 for s in st),
            stamp_s=self.world.time_s,
        )

    def stop(self) -> None:
        """Hold the fingers where they are."""
        with self.world.lock:
            st = self.world.bc.getJointStates(self.world.robot, self._joints)
        for j, s in zip(self._joints, st, strict=True):
            self.world.bc.setJointMotorControl2(
                self.world.robot, j, pybullet.POSITION_CONTROL, targetPosition=s[0], force=self._force_n
            )
