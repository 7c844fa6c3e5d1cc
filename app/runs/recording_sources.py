"""Where a recording's robot data comes from: the simulated world itself (a physics step hook,
for runs and trials that host their cell), or the device nodes' ``state`` and ``frame`` keys on
zenoh (a service, whose devices are elsewhere — simulated or real)."""

from __future__ import annotations

import contextlib
import json
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import pybullet
import zenoh

from scoopcell.app.runs.recording import RecordingCamera, RunRecording, recording_path
from scoopcell.app.runs.run_log import RunLog
from scoopcell.sim_cell.physics_world import PhysicsWorld


def record_sim_world(
    recording: RunRecording, world: PhysicsWorld, tcp_pose: Callable[[], np.ndarray], period_s: float = 0.05
) -> None:
    """Sample the world every ``period_s`` of simulated time into ``recording``, on a timeline
    that starts now: the arm's joints (rad), its TCP pose and its links as a skeleton (m, world
    frame), the gripper's moving joints, the wrist's reaction force and torque at the flange
    (N, N·m, flange frame), and where each free body (the items) truly is."""
    bc, robot, idx = world.bc, world.robot, world.idx
    origin_s = world.time_s
    arm_joints = list(idx.arm_joints)
    names = [bc.getJointInfo(robot, j)[1].decode() for j in arm_joints]
    gripper = [
        (j, bc.getJointInfo(robot, j)[1].decode())
        for j in range(idx.flange_joint + 1, bc.getNumJoints(robot))
        if bc.getJointInfo(robot, j)[2] != pybullet.JOINT_FIXED
    ]

    def sample() -> None:
        t = world.time_s - origin_s
        q = np.array([bc.getJointState(robot, j)[0] for j in arm_joints])
        recording.arm(t, q, tcp_pose(), names)
        links = [bc.getBasePositionAndOrientation(robot)[0]] + [bc.getLinkState(robot, j)[4] for j in arm_joints]
        recording.strip(t, "world/arm", np.asarray(links))
        if gripper:
            recording.scalars(t, "gripper", {n: bc.getJointState(robot, j)[0] for j, n in gripper})
        fx, fy, fz, tx, ty, tz = bc.getJointState(robot, idx.flange_joint)[2]
        recording.scalars(t, "ft/force_n", {"x": fx, "y": fy, "z": fz})
        recording.scalars(t, "ft/torque_nm", {"x": tx, "y": ty, "z": tz})
        items, labels = [], []
        for k in range(bc.getNumBodies()):
            body = bc.getBodyUniqueId(k)
            if body != robot and bc.getDynamicsInfo(body, -1)[0] > 0.0:
                items.append(bc.getBasePositionAndOrientation(body)[0])
                labels.append(bc.getBodyInfo(body)[1].decode() or f"body{body}")
        if items:
            recording.points(t, "world/items", np.asarray(items), labels)

    world.add_step_hook(sample, period_s)


class DeviceStreamRecorder:
    """Records what cell ``cell_id``'s device nodes publish — every ``dev/<name>/state`` (an
    arm's joints, a gripper's or hand's state, a wrench) and every camera ``frame`` — on a
    timeline of ``clock()`` since now (the clock the controller stamps its events with)."""

    def __init__(
        self, session: zenoh.Session, cell_id: str, recording: RunRecording, clock: Callable[[], float]
    ) -> None:
        self.recording = recording
        origin_s = clock()
        self._t = lambda: clock() - origin_s
        prefix = f"scoopcell/{cell_id}/dev"
        self._subs = [
            session.declare_subscriber(f"{prefix}/*/state", self._on_state),
            session.declare_subscriber(f"{prefix}/*/frame", self._on_frame),
        ]

    def _on_state(self, sample: zenoh.Sample) -> None:
        try:
            msg = json.loads(sample.payload.to_bytes())
            device = str(sample.key_expr).split("/")[-2]
            state = msg["state"]
        except (ValueError, KeyError, TypeError, IndexError):
            return  # a garbled sample is not recorded
        t = self._t()
        if not isinstance(state, dict):
            return
        if "q_rad" in state:
            self.recording.arm(t, np.asarray(state["q_rad"], float), None)
        elif numbers := _numbers(state):
            self.recording.scalars(t, device, numbers)

    def _on_frame(self, sample: zenoh.Sample) -> None:
        self.recording.frame_jpeg(self._t(), sample.payload.to_bytes())

    def close(self) -> None:
        """Stop recording the streams."""
        for s in self._subs:
            s.undeclare()
        self._subs = []


def _numbers(state: dict[str, Any]) -> dict[str, float]:
    """The numeric fields of a state message, lists flattened (``force_n/0``)."""
    out: dict[str, float] = {}
    for k, v in state.items():
        if isinstance(v, bool):
            out[k] = float(v)
        elif isinstance(v, int | float):
            out[k] = float(v)
        elif isinstance(v, list) and all(isinstance(x, int | float) for x in v):
            out.update({f"{k}/{i}": float(x) for i, x in enumerate(v)})
    return {k: v for k, v in out.items() if k != "stamp_s"}


def open_run_recording(stack: contextlib.ExitStack, log: RunLog) -> RunRecording:
    """A recording of the run in ``log``'s folder, every event of the log in it, closed when
    ``stack`` unwinds (before the log: the stack unwinds in reverse)."""
    recording = RunRecording(recording_path(log.dir), log.run_id)
    stack.callback(recording.close)
    log.listeners.append(recording.event_line)
    return recording


class TrialRecording:
    """A campaign trial's recording (``trials --record``): the simulated world sampled, the
    frames the controller reads, the executor's and the cell machine's events — all on the
    trial's simulated time since it started."""

    def __init__(self, path: Path, name: str, world: PhysicsWorld, tcp_pose: Callable[[], np.ndarray]) -> None:
        self.recording = RunRecording(path, name)
        self._world = world
        self._t0 = world.time_s
        record_sim_world(self.recording, world, tcp_pose)

    def _t(self) -> float:
        return round(self._world.time_s - self._t0, 3)

    def camera(self, camera: Any) -> RecordingCamera:
        """``camera`` with its frames recorded."""
        return RecordingCamera(camera, self.recording)

    def on_task_event(self, name: str, data: dict[str, Any]) -> None:
        """An executor's ``on_event``."""
        self.recording.task_event(name, data, self._t())

    def on_cell_event(self, event: dict[str, Any]) -> None:
        """The cell controller's ``on_event`` (its transitions)."""
        self.recording.event({**event, "sim_time_s": self._t()})

    def close(self) -> None:
        """Write the file's end."""
        self.recording.close()
