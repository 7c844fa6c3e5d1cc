"""A separate process serving an arm node whose motions take long (as real ones do), so a test
can kill it mid-call. Run: python -m tests.peers.slow_arm_node PORT CELL_ID"""

from __future__ import annotations

import sys
import threading
import time

import numpy as np

from scoopcell.devices.interfaces import JointState, MoveResult, Wrench
from scoopcell.devices.zenoh_node import DeviceNode
from tests.peers.zenoh_helpers import listening_session


class SlowArm:
    """An arm whose moves last 30 s unless stopped."""

    def __init__(self) -> None:
        self._stop = threading.Event()

    def joint_state(self) -> JointState:
        return JointState(np.zeros(6), np.zeros(6), np.zeros(6), time.monotonic())

    def tcp_pose(self) -> np.ndarray:
        return np.eye(4)

    def _move(self) -> MoveResult:
        self._stop.clear()
        stopped = self._stop.wait(30.0)
        return MoveResult("stopped" if stopped else "done", 0.0, np.zeros(6), np.eye(4))

    def move_joints(self, q_rad: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        return self._move()

    def move_to_pose(self, T_world_tcp: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        return self._move()

    def move_linear(self, T_world_tcp: np.ndarray, speed_m_s: float | None = None) -> MoveResult:
        return self._move()

    def guarded_move_linear(
        self, T_world_tcp: np.ndarray, force_threshold_n: float, speed_m_s: float | None = None
    ) -> MoveResult:
        return self._move()

    def stop(self) -> None:
        self._stop.set()

    def wrench(self) -> Wrench:
        return Wrench(np.zeros(3), np.zeros(3), time.monotonic())


def main() -> None:
    port, cell_id = int(sys.argv[1]), sys.argv[2]
    session = listening_session(port)
    node = DeviceNode(session, cell_id, "arm", "arm", SlowArm(), state_period_s=0.05)
    print("ready", flush=True)
    try:
        while True:
            time.sleep(1.0)
    finally:
        node.close()
        session.close()


if __name__ == "__main__":
    main()
