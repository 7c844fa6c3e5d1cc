"""The simulated Double-Scoop Gripper as a Gripper backend: its two tendon motors as
position-controlled joints with an effort limit.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import pybullet

from scoopcell.devices.command_checks import check_effort, check_opening
from scoopcell.devices.interfaces import GripperState
from scoopcell.planners.grippers.dsg import DoubleScoopGripperSpec
from scoopcell.sim_cell.physics_world import PhysicsWorld


class DsgJointIndices(Protocol):
    """The Double-Scoop Gripper's joints in the robot body: its two tendon-driven fingers and
    the spring hinges of its scoops."""

    @property
    def finger_joints(self) -> tuple[int, ...]: ...
    @property
    def hinge_joints(self) -> tuple[int, ...]: ...


class SimGripper:
    """The Double-Scoop Gripper's two tendon motors (MX-28-like position servos with speed and
    torque limits) and the passive spring hinges of its scoops."""

    def __init__(
        self,
        world: PhysicsWorld,
        spec: DoubleScoopGripperSpec,
        joints: DsgJointIndices,
        wait_timeout_s: float = 3.0,
    ) -> None:
        self.world = world
        self.spec = spec
        self.wait_timeout_s = wait_timeout_s
        self._fingers = list(joints.finger_joints)
        self._hinges = list(joints.hinge_joints)
        self._target = 0.0
        self._moving_since_command = False
        self._command_time_s = 0.0
        self._last_hinge_torques: list[float] = []
        self._get_states = world.bc.getJointStates
        self._command(0.0, 1.0)
        world.add_step_hook(self._hinge_springs, period_s=world.control_period_s)
        world.add_step_hook(self._watch_motion, period_s=world.control_period_s)

    def _hinge_springs(self) -> None:
        states = self._get_states(self.world.robot, self._hinges)
        k, pre = self.spec.hinge_stiffness_nm_per_rad, self.spec.hinge_preload_nm
        torques = [-(pre + k * s[0]) - 0.01 * s[1] for s in states]
        if torques != self._last_hinge_torques:  # at rest on its stop a hinge needs no new command
            self.world.bc.setJointMotorControlArray(
                self.world.robot, self._hinges, pybullet.TORQUE_CONTROL, forces=torques
            )
            self._last_hinge_torques = torques

    def _command(self, q_rad: float, effort: float) -> None:
        ratio = self.spec.tendon_ratio
        servo = self.spec.servo
        self._target = q_rad
        self._moving_since_command = True
        self._command_time_s = self.world.time_s
        self.world.request_fine_steps("gripper", True)
        for j in self._fingers:
            self.world.bc.setJointMotorControl2(
                self.world.robot,
                j,
                pybullet.POSITION_CONTROL,
                targetPosition=q_rad,
                maxVelocity=servo.max_speed_rad_s * ratio,
                force=effort * servo.stall_torque_nm / ratio,
                positionGain=servo.position_gain,
            )

    def _finger_q(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        states = self.world.bc.getJointStates(self.world.robot, self._fingers)
        return (
            np.array([s[0] for s in states]),
            np.array([s[1] for s in states]),
            np.array([s[3] for s in states]),
        )

    def _settled(self) -> bool:
        # At rest: at the target, or held back by what the scoops press on (load limit).
        _, qd, _ = self._finger_q()
        return bool(np.all(np.abs(qd) < 0.02))

    def _watch_motion(self) -> None:
        # Scoops in motion get the fine contact step until they come to rest.
        if not self._moving_since_command:
            return
        if self.world.time_s - self._command_time_s > 0.02 and self._settled():
            self._moving_since_command = False
            self.world.request_fine_steps("gripper", False)

    def _wait(self) -> None:
        self.world.step(10)
        self.world.run_until(self._settled, self.wait_timeout_s)

    def open(self, opening_m: float, wait: bool = True) -> GripperState:
        """Open so the scoop tips are ``opening_m`` apart (clipped to the mechanical range)."""
        check_opening(opening_m)
        self._command(self.spec.open_angle_for_width(opening_m), 1.0)
        if wait:
            self._wait()
        return self.state()

    def close(self, effort: float = 1.0, wait: bool = True) -> GripperState:
        """Close the scoops with at most ``effort`` of the stall torque."""
        check_effort(effort)
        self._command(0.0, effort)
        if wait:
            self._wait()
        return self.state()

    def state(self) -> GripperState:
        """Motor positions and loads, the tip opening, and whether the fingers still move."""
        with self.world.lock:
            q, qd, tau = self._finger_q()
        ratio = self.spec.tendon_ratio
        stall = self.spec.servo.stall_torque_nm
        opening = 2.0 * float(np.mean([self.spec.tip_half_opening_m(float(qi)) for qi in q]))
        return GripperState(
            motor_position_rad=tuple(float(x) / ratio for x in q),
            motor_load=tuple(float(t) * ratio / stall for t in tau),
            opening_m=opening,
            moving=bool(np.any(np.abs(qd) > 0.02)),
            stamp_s=self.world.time_s,
        )

    def stop(self) -> None:
        """Hold the fingers where they are."""
        with self.world.lock:
            q, _, _ = self._finger_q()
            self._command(float(np.mean(q)), 1.0)
