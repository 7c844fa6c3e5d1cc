"""The UR5 RTDE backend's mapping onto ur-rtde calls.

There is no URSim here, so these tests run the backend against stand-ins for ur-rtde's
RTDEControlInterface / RTDEReceiveInterface that record every call and play a simple robot
(joints follow servoJ; moveL completes after its duration). They check what we send — frames,
rates, limits, stops — not the robot's own behaviour.
"""

from __future__ import annotations

import threading
import time

import numpy as np
import pytest

from scoopcell.behaviors.top_down import T_world_tcp_down
from scoopcell.devices.errors import DeviceError, MotionRejected
from scoopcell.devices.ur.rtde_arm import URConfig, URRtdeArm, pose_matrix, pose_vector
from scoopcell.planners.trajectory import MotionLimits
from scoopcell.planners.tray.cell_spec import CellSpec
from scoopcell.sim_cell.tray.cell import make_kinematics


class StandInRobot:
    def __init__(self, kin, q0: np.ndarray) -> None:
        self.kin, self.q = kin, q0.copy()
        self.T_base_world = np.linalg.inv(kin.T_world_base)
        self.force = np.zeros(6)
        self.protective = False
        self.calls: list[tuple[str, tuple]] = []
        self.move_l: tuple[list[float], float] | None = None  # target, end time


class StandInControl:
    def __init__(self, robot: StandInRobot) -> None:
        self.r = robot

    def __getattr__(self, name: str):
        def record(*args):
            self.r.calls.append((name, args))

        return record

    def servoJ(self, q, v, a, t, lookahead, gain):
        self.r.calls.append(("servoJ", (q, v, a, t, lookahead, gain)))
        self.r.q = np.asarray(q)

    def initPeriod(self):
        return time.monotonic()

    def waitPeriod(self, t):
        pass

    def moveL(self, pose, speed, acc, asynchronous):
        self.r.calls.append(("moveL", (pose, speed, acc, asynchronous)))
        self.r.move_l = (pose, time.monotonic() + 0.2)

    def getAsyncOperationProgress(self):
        if self.r.move_l is None:
            return -1
        pose, end = self.r.move_l
        if time.monotonic() < end:
            return 0
        T_world = self.r.kin.T_world_base @ pose_matrix(pose)
        self.r.q = self.r.kin.ik(T_world, self.r.q).q_rad
        self.r.move_l = None
        return -1


class StandInReceive:
    def __init__(self, robot: StandInRobot) -> None:
        self.r = robot

    def getActualQ(self):
        return self.r.q.tolist()

    def getActualQd(self):
        return [0.0] * 6

    def getActualCurrent(self):
        return [0.0] * 6

    def getActualTCPPose(self):
        return pose_vector(self.r.T_base_world @ self.r.kin.fk(self.r.q))

    def getActualTCPForce(self):
        return self.r.force.tolist()

    def getSafetyMode(self):
        return 3 if self.r.protective else 1

    def isProtectiveStopped(self):
        return self.r.protective

    def isEmergencyStopped(self):
        return False

    def disconnect(self):
        pass


@pytest.fixture()
def ur(cell: CellSpec):
    kin = make_kinematics(cell)
    robot = StandInRobot(kin, np.asarray(cell.arm.home_q_rad))
    arm = URRtdeArm(
        URConfig(host="192.0.2.10"),
        kin,
        MotionLimits.from_safety(cell.safety),
        cell.gripper.T_flange_tcp(),
        control_factory=lambda host: StandInControl(robot),
        receive_factory=lambda host: StandInReceive(robot),
    )
    arm.connect()
    yield arm, robot
    arm.disconnect()


def test_connect_sets_the_gripper_tcp(ur, cell: CellSpec) -> None:
    _, robot = ur
    name, args = robot.calls[0]
    assert name == "setTcp" and args[0][2] == pytest.approx(cell.gripper.tcp_offset_m)


def test_joint_move_streams_servoj_at_500hz_within_limits(ur, cell: CellSpec) -> None:
    arm, robot = ur
    q0 = robot.q.copy()
    q1 = q0 + np.array([0.4, -0.2, 0.3, 0.0, 0.1, -0.5])
    r = arm.move_joints(q1)
    assert r.status == "done"
    servo = [a for n, a in robot.calls if n == "servoJ"]
    qs = np.array([a[0] for a in servo])
    assert all(a[3] == 0.002 for a in servo)
    dur = len(servo) * 0.002
    assert 0.5 < dur < 5.0
    np.testing.assert_allclose(qs[-1], q1, atol=1e-6)
    speed = np.abs(np.diff(qs, axis=0)) / 0.002
    assert np.all(speed <= np.asarray(cell.safety.max_joint_speed_rad_s) * 1.001)
    assert ("servoStop", (4.0,)) in robot.calls


def test_linear_move_goes_to_the_base_frame_and_is_asynchronous(ur, cell: CellSpec) -> None:
    arm, robot = ur
    T = T_world_tcp_down((0.5, -0.2, 0.2), 0.0)
    r = arm.move_linear(T, speed_m_s=3.0)
    assert r.status == "done"
    (pose, speed, _acc, asynchronous) = next(a for n, a in robot.calls if n == "moveL")
    assert asynchronous is True
    assert speed == pytest.approx(cell.safety.max_tcp_speed_m_s)  # clipped to the safety limit
    assert pose[2] == pytest.approx(0.2 - cell.arm.base_pose.xyz_m[2])  # base frame, 0.3 m lower
    np.testing.assert_allclose(arm.tcp_pose()[:3, 3], [0.5, -0.2, 0.2], atol=1e-4)


def test_guarded_move_zeroes_the_sensor_and_stops_on_force(ur) -> None:
    arm, robot = ur
    T = arm.tcp_pose()
    T[2, 3] -= 0.1
    threading.Timer(0.05, lambda: robot.force.__setitem__(2, 12.0)).start()
    r = arm.guarded_move_linear(T, force_threshold_n=8.0, speed_m_s=0.05)
    names = [n for n, _ in robot.calls]
    assert r.status == "contact"
    assert names.index("zeroFtSensor") < names.index("moveL") < names.index("stopL")


def test_stop_from_another_thread_stops_the_robot(ur) -> None:
    arm, robot = ur
    out = []
    t = threading.Thread(
        target=lambda: out.append(arm.move_linear(T_world_tcp_down((0.5, 0.0, 0.25), 0.0), 0.05))
    )
    t.start()
    time.sleep(0.05)
    arm.stop()
    t.join(2.0)
    assert out[0].status == "stopped"
    assert "stopJ" in [n for n, _ in robot.calls] and "stopL" in [n for n, _ in robot.calls]


def test_refusals_send_nothing(ur) -> None:
    arm, robot = ur
    n0 = len(robot.calls)
    with pytest.raises(MotionRejected, match="outside"):
        arm.move_joints(np.array([0, 0, 4.0, 0, 0, 0]))
    with pytest.raises(MotionRejected, match="out of reach"):
        arm.move_linear(T_world_tcp_down((2.0, 0.0, 0.3), 0.0))
    robot.protective = True
    with pytest.raises(DeviceError, match="protective stop"):
        arm.move_joints(robot.q)
    assert not [n for n, _ in robot.calls[n0:] if n in ("servoJ", "moveL")]


def test_force_mode_move_keeps_a_set_force_along_the_normal(ur) -> None:
    arm, robot = ur
    T = arm.tcp_pose()
    T[2, 3] -= 0.05  # slide down ...
    r = arm.force_move_linear(T, normal_world=np.array([1.0, 0.0, 0.0]), force_n=5.0, speed_m_s=0.05)
    assert r.status == "done"
    fm = [a for n, a in robot.calls if n == "forceMode"]
    assert len(fm) >= 2  # refreshed while the move runs
    task, selection, wrench, ftype, limits = fm[0]
    assert limits[2] == 0.05  # the compliant axis is speed-limited
    assert selection == [0, 0, 1, 0, 0, 0] and wrench[2] == 5.0 and ftype == 2
    # ... pressing along world +x: the task frame's z axis is +x of the base (base not rotated).
    z_axis = pose_matrix(task)[:3, 2]
    np.testing.assert_allclose(z_axis, [1.0, 0.0, 0.0], atol=1e-9)
    names = [n for n, _ in robot.calls]
    assert (
        names.index("forceMode") < names.index("moveL") < len(names) - 1 - names[::-1].index("forceModeStop")
    )
    with pytest.raises(MotionRejected):
        arm.force_move_linear(T, normal_world=np.zeros(3), force_n=5.0)
