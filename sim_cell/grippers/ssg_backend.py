"""The simulated Soft ScoopGripper as a ScoopHand backend: its four motors (two dovetails,
the finger tendon and the scoop) as position-controlled joints.
"""

from __future__ import annotations

from typing import Protocol

import numpy as np
import pybullet

from scoopcell.devices.command_checks import check_dovetails, check_effort
from scoopcell.devices.interfaces import ScoopHandState
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
from scoopcell.sim_cell.physics_world import PhysicsWorld


class SsgJointIndices(Protocol):
    """The Soft ScoopGripper's joints in the robot body: the two dovetails, the flexion joints
    of the right and left fingers (the finger tendon) and the scoop's hinge (the scoop tendon)."""

    @property
    def dovetail_joints(self) -> tuple[int, int]: ...
    @property
    def flex_joints_r(self) -> tuple[int, ...]: ...
    @property
    def flex_joints_l(self) -> tuple[int, ...]: ...
    @property
    def scoop_joint(self) -> int: ...


class SimScoopHand:
    """The SSG's four Dynamixel motors on the simulated hand: the two dovetails are position
    servos; the finger tendon drives every flexion joint of both fingers toward full flexion
    with a per-joint torque limit (so each phalanx stops where it touches); the scoop tendon
    drives the hinge with a torque limit. ``wait`` steps the world until nothing moves."""

    def __init__(
        self,
        world: PhysicsWorld,
        spec: SoftScoopGripperSpec,
        idx: SsgJointIndices,
        wait_timeout_s: float = 2.0,
    ) -> None:
        self.world = world
        self.spec = spec
        self.wait_timeout_s = wait_timeout_s
        self._dovetails = list(idx.dovetail_joints)
        self._flex = [*idx.flex_joints_r, *idx.flex_joints_l]
        self._n_flex_r = len(idx.flex_joints_r)
        self._scoop = idx.scoop_joint
        self._flex_force = 0.0
        self._scoop_force = spec.scoop_effort_nm
        self._all = [*self._dovetails, *self._flex, self._scoop]
        with world.lock:
            self._position(
                self._dovetails, [0.0, 0.0], spec.servo.stall_torque_nm, spec.servo.max_speed_rad_s
            )
            self._position(
                self._flex, [0.0] * len(self._flex), spec.flex_effort_per_joint_nm, spec.flex_speed_rad_s
            )
            self._position([self._scoop], [0.0], spec.scoop_effort_nm, spec.scoop_speed_rad_s)

    def _position(self, joints: list[int], targets: list[float], force_nm: float, speed_rad_s: float) -> None:
        for j, q in zip(joints, targets, strict=True):
            self.world.bc.setJointMotorControl2(
                self.world.robot,
                j,
                pybullet.POSITION_CONTROL,
                targetPosition=q,
                force=force_nm,
                maxVelocity=speed_rad_s,
                positionGain=0.3,
            )

    def _still(self) -> bool:
        states = self.world.bc.getJointStates(self.world.robot, self._all)
        return all(abs(s[1]) < 0.02 for s in states)

    def _wait(self) -> None:
        self.world.request_fine_steps("ssg_hand", True)
        try:
            self.world.step(12)
            self.world.run_until(self._still, self.wait_timeout_s)
        finally:
            self.world.request_fine_steps("ssg_hand", False)

    def _done(self, wait: bool) -> ScoopHandState:
        if wait:
            self._wait()
        return self.state()

    def set_dovetails(self, theta_r_rad: float, theta_l_rad: float, wait: bool = True) -> ScoopHandState:
        """Turn the fingers' flexion planes to θR, θL (rad, within ±max_dovetail_rad)."""
        check_dovetails(theta_r_rad, theta_l_rad, self.spec.max_dovetail_rad)
        with self.world.lock:
            self._position(
                self._dovetails,
                [theta_r_rad, theta_l_rad],
                self.spec.servo.stall_torque_nm,
                self.spec.servo.max_speed_rad_s,
            )
        return self._done(wait)

    def flex_fingers(self, effort: float = 1.0, wait: bool = True) -> ScoopHandState:
        """Pull the finger tendon: every flexion joint toward full flexion, at most ``effort`` ×
        the joint torque."""
        check_effort(effort)
        self._flex_force = effort * self.spec.flex_effort_per_joint_nm
        with self.world.lock:
            self._position(
                self._flex,
                [self.spec.max_flex_rad] * len(self._flex),
                self._flex_force,
                self.spec.flex_speed_rad_s,
            )
        return self._done(wait)

    def extend_fingers(self, wait: bool = True) -> ScoopHandState:
        """Release the tendon: the fingers straighten."""
        self._flex_force = self.spec.flex_effort_per_joint_nm
        with self.world.lock:
            self._position(self._flex, [0.0] * len(self._flex), self._flex_force, self.spec.flex_speed_rad_s)
        return self._done(wait)

    def close_scoop(self, effort: float = 1.0, wait: bool = True) -> ScoopHandState:
        """Pull the scoop tendon: the scoop turns toward the fingers with at most ``effort`` ×
        its torque."""
        check_effort(effort)
        self._scoop_force = effort * self.spec.scoop_effort_nm
        with self.world.lock:
            self._position(
                [self._scoop], [self.spec.scoop_max_close_rad], self._scoop_force, self.spec.scoop_speed_rad_s
            )
        return self._done(wait)

    def open_scoop(self, wait: bool = True) -> ScoopHandState:
        """Lay the scoop flat again."""
        self._scoop_force = self.spec.scoop_effort_nm
        with self.world.lock:
            self._position([self._scoop], [0.0], self._scoop_force, self.spec.scoop_speed_rad_s)
        return self._done(wait)

    def state(self) -> ScoopHandState:
        """The four motors' angles and loads."""
        with self.world.lock:
            st = self.world.bc.getJointStates(self.world.robot, self._all)
        q = [s[0] for s in st]
        tau = [s[3] for s in st]
        n = self._n_flex_r
        flex_r, flex_l = q[2 : 2 + n], q[2 + n : 2 + 2 * n]
        servo = self.spec.servo.stall_torque_nm
        flex_tau = float(np.mean(np.abs(tau[2 : 2 + 2 * n])))
        return ScoopHandState(
            dovetail_rad=(q[0], q[1]),
            flex_rad=(float(np.mean(flex_r)), float(np.mean(flex_l))),
            scoop_rad=q[-1],
            load=(
                tau[0] / servo,
                tau[1] / servo,
                flex_tau / max(self.spec.flex_effort_per_joint_nm, 1e-9),
                tau[-1] / max(self.spec.scoop_effort_nm, 1e-9),
            ),
            moving=any(abs(s[1]) > 0.02 for s in st),
            stamp_s=self.world.time_s,
        )

    def stop(self) -> None:
        """Hold every motor where it is."""
        with self.world.lock:
            st = self.world.bc.getJointStates(self.world.robot, self._all)
            q = [s[0] for s in st]
            spec = self.spec
            self._position(self._dovetails, q[:2], spec.servo.stall_torque_nm, spec.servo.max_speed_rad_s)
            self._position(
                self._flex, q[2:-1], self._flex_force or spec.flex_effort_per_joint_nm, spec.flex_speed_rad_s
            )
            self._position([self._scoop], [q[-1]], self._scoop_force, spec.scoop_speed_rad_s)

    def health(self) -> str | None:
        """Simulated motors never fault by themselves."""
        return None
