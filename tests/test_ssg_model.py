"""The generated Soft ScoopGripper in PyBullet: the synergy closure of the fingers stops on an
object lying on the scoop (each phalanx joint force-limited), the scoop hinge lifts."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pybullet
import pybullet_data
from pybullet_utils.bullet_client import BulletClient

from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
from scoopcell.sim_cell.grippers.ssg_model import DOVETAIL_JOINTS, SCOOP_JOINT, flexion_joints, write_ssg_urdf


def test_fingers_close_on_an_apple_lying_on_the_scoop(tmp_path: Path) -> None:
    g = SoftScoopGripperSpec()
    bc = BulletClient(connection_mode=pybullet.DIRECT)
    try:
        bc.setAdditionalSearchPath(pybullet_data.getDataPath())
        bc.setGravity(0, 0, -9.81)
        hand = bc.loadURDF(str(write_ssg_urdf(tmp_path / "ssg.urdf", g)), [0, 0, 0.2], useFixedBase=True)
        names = {bc.getJointInfo(hand, j)[1].decode(): j for j in range(bc.getNumJoints(hand))}
        assert set(DOVETAIL_JOINTS) | {SCOOP_JOINT} | set(flexion_joints("r", g)) | set(
            flexion_joints("l", g)
        ) <= set(names)
        r = 0.0375
        shape = bc.createCollisionShape(pybullet.GEOM_SPHERE, radius=r)
        apple = bc.createMultiBody(0.068, shape, basePosition=[0.0, 0.0, 0.2 + r + 0.001])
        bc.changeDynamics(apple, -1, rollingFriction=0.001, spinningFriction=0.001)
        for j in (names[SCOOP_JOINT], *(names[d] for d in DOVETAIL_JOINTS)):
            bc.setJointMotorControl2(hand, j, pybullet.POSITION_CONTROL, targetPosition=0.0, force=5.0)
        flex = [names[n] for side in ("r", "l") for n in flexion_joints(side, g)]
        for _ in range(120):
            bc.stepSimulation()
        # The synergy: every flexion joint driven to the same (full) angle, force-limited.
        bc.setJointMotorControlArray(
            hand,
            flex,
            pybullet.POSITION_CONTROL,
            targetPositions=[g.max_flex_rad] * len(flex),
            forces=[0.3] * len(flex),
        )
        for _ in range(480):
            bc.stepSimulation()
        touching = {
            bc.getJointInfo(hand, c[3])[12].decode()[:-1]
            for c in bc.getContactPoints(hand, apple)
            if c[3] >= 0
        }
        assert {"ssg_phalanx_r", "ssg_phalanx_l"} <= touching, touching  # both fingers on the apple
        q = np.array([s[0] for s in bc.getJointStates(hand, flex)])
        assert (q < g.max_flex_rad - 0.05).any()  # held back by the apple, not at the stop
        pos, _ = bc.getBasePositionAndOrientation(apple)
        assert abs(pos[0]) < 0.05 and pos[2] > 0.2  # still on the scoop
        # The scoop's hinge lifts the tip (the second tendon motor closing it).
        bc.setJointMotorControl2(
            hand, names[SCOOP_JOINT], pybullet.POSITION_CONTROL, targetPosition=0.5, force=5.0
        )
        for _ in range(240):
            bc.stepSimulation()
        assert bc.getJointState(hand, names[SCOOP_JOINT])[0] > 0.2
    finally:
        bc.disconnect()
