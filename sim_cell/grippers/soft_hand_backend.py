"""The simulated Pisa/IIT SoftHand as a ``SynergyHand``: one tendon target σ drives every
flexion joint toward ``ratio · σ`` with a per-joint torque limit (the adaptive synergy: a
phalanx that meets the object stops, the rest go on wrapping); open, only the ligaments' weak
torque holds the digits straight, so one that lands on the object yields; a scoop's passive hinge
is pulled by a weak servo (the printed hinge's spring) toward ``scoop_spring_rad``, beyond the
stop its joint's range ends at, so contacts turn it in and nothing turns it out."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import pybullet

from scoopcell.devices.command_checks import check_effort
from scoopcell.devices.interfaces import SynergyHandState
from scoopcell.planners.grippers.soft_hand import SoftHandSpec
from scoopcell.sim_cell.grippers.soft_hand_model import SCOOP_PREFIX, joint_names
from scoopcell.sim_cell.physics_world import PhysicsWorld

HINGE_HOLD_NM = 0.3  # the passive hinge's spring, as a torque limit about its rest angle


@dataclass(frozen=True)
class SoftHandJoints:
    """The hand's joints in its body: each flexion joint with its synergy ratio, and the
    scoop's hinge (None without a scoop)."""

    body: int
    synergy: tuple[tuple[int, float], ...]
    scoop_hinge: int | None

    @classmethod
    def find(cls, bc: Any, body: int, spec: SoftHandSpec) -> SoftHandJoints:
        """Look the joints up by name in ``body`` of the client ``bc`` (a BulletClient)."""
        index = {bc.getJointInfo(body, j)[1].decode(): j for j in range(bc.getNumJoints(body))}
        synergy = tuple(
            (index[name], ratio)
            for d in spec.digits
            for name, ratio in zip(joint_names(d), d.joint_ratios, strict=True)
        )
        return cls(body, synergy, index.get(f"{SCOOP_PREFIX}_hinge"))


class SimSoftHand:
    """The SoftHand's one motor on the simulated hand (see the module doc); ``wait`` steps the
    world until nothing moves."""

    def __init__(
        self, world: PhysicsWorld, spec: SoftHandSpec, joints: SoftHandJoints, wait_timeout_s: float = 3.0
    ) -> None:
        self.world = world
        self.spec = spec
        self.joints = joints
        self.wait_timeout_s = wait_timeout_s
        self._closure = 0.0
        self._force_nm = spec.open_hold_nm
        with world.lock:
            self._drive(0.0)
            if joints.scoop_hinge is not None:
                world.bc.setJointMotorControl2(
                    joints.body,
                    joints.scoop_hinge,
                    pybullet.POSITION_CONTROL,
                    targetPosition=spec.scoop_spring_rad,
                    force=HINGE_HOLD_NM,
                )

    def _drive(self, closure: float) -> None:
        sigma = closure * self.spec.max_synergy_rad
        for j, ratio in self.joints.synergy:
            self.world.bc.setJointMotorControl2(
                self.joints.body,
                j,
                pybullet.POSITION_CONTROL,
                targetPosition=ratio * sigma,
                force=self._force_nm,
                maxVelocity=self.spec.synergy_speed_rad_s,
                positionGain=0.3,
            )

    def _still(self) -> bool:
        states = self.world.bc.getJointStates(self.joints.body, [j for j, _ in self.joints.synergy])
        return all(abs(s[1]) < 0.02 for s in states)

    def _done(self, wait: bool) -> SynergyHandState:
        if wait:
            self.world.step(12)
            self.world.run_until(self._still, self.wait_timeout_s)
        return self.state()

    def close(self, effort: float = 1.0, wait: bool = True) -> SynergyHandState:
        """Pull the tendon to the synergy's full target with at most ``effort`` × the torque."""
        check_effort(effort)
        self._closure, self._force_nm = 1.0, effort * self.spec.synergy_effort_nm
        with self.world.lock:
            self._drive(1.0)
        return self._done(wait)

    def open(self, wait: bool = True) -> SynergyHandState:
        """Release the tendon: the ligaments straighten the digits (``open_hold_nm``)."""
        self._closure, self._force_nm = 0.0, self.spec.open_hold_nm
        with self.world.lock:
            self._drive(0.0)
        return self._done(wait)

    def state(self) -> SynergyHandState:
        """The tendon's closure, the joints' mean flexion and the motor's load."""
        ids = [j for j, _ in self.joints.synergy]
        with self.world.lock:
            states = self.world.bc.getJointStates(self.joints.body, ids)
        flex = sum(s[0] for s in states) / len(states)
        load = max(abs(s[3]) for s in states) / max(self._force_nm, 1e-9)
        moving = any(abs(s[1]) > 0.02 for s in states)
        return SynergyHandState(self._closure, flex, min(load, 1.0), moving, self.world.time_s)

    def stop(self) -> None:
        """Hold every joint where it is."""
        ids = [j for j, _ in self.joints.synergy]
        with self.world.lock:
            for j, s in zip(ids, self.world.bc.getJointStates(self.joints.body, ids), strict=True):
                self.world.bc.setJointMotorControl2(
                    self.joints.body, j, pybullet.POSITION_CONTROL, targetPosition=s[0], force=self._force_nm
                )
