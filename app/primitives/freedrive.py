"""Demonstrations on the real UR5 by freedrive (thesis ch. 4.2.1: users guided the arm by hand):
the arm in teach mode (RTDE ``teachMode``), the TCP pose and the hand's motors recorded at a
fixed rate, the operator's keys (a terminal, or a file of them) telling the recorder what
happens:

    c   the fingers close here: the pose now is the pre-grasp; the arm holds still
        (``endTeachMode``) while the hand flexes its fingers and closes its scoop, then it is
        free again for the operator to lift and carry the object
    y   the object is held at the drop-off: the episode ends, kept
    n   it fell: the episode ends, written with ``held`` false
    q   give up (before ``c``: nothing is written)

Whatever ends the session — a key, the time limit, a vanished device, Ctrl-C — the arm leaves
teach mode; the frames recorded so far are saved beside the dataset when the session did not
end with an episode (``aborted_frames_<date-time>.npz``)."""

from __future__ import annotations

import contextlib
import queue
import threading
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Protocol

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.app.primitives.dataset import Episode
from scoopcell.app.primitives.recorder import FrameRecorder
from scoopcell.app.primitives.teleop import KeySource
from scoopcell.devices.interfaces import ScoopHand
from scoopcell.planners.primitives.object_model import ObjectFrame
from scoopcell.planners.primitives.pregrasp import pose_vector

FREEDRIVE_KEYS = frozenset("cynq")


class FreedriveArm(Protocol):
    """An arm an operator can move by hand (``URRtdeArm``): teach mode on and off, and its TCP."""

    def start_freedrive(self) -> None:
        """Let the operator move the arm by hand."""
        ...

    def end_freedrive(self) -> None:
        """Hold the arm where it is."""
        ...

    def tcp_pose(self) -> np.ndarray:
        """T_world_tcp (4×4, m)."""
        ...


@dataclass(frozen=True)
class FreedriveSettings:
    """The recording rate (Hz; the episode's fps), how long a session may last (s), the
    operator's name (the episode's ``user``), the hand's efforts on ``c``."""

    rate_hz: int = 125
    timeout_s: float = 600.0
    operator: str = "operator"
    flex_effort: float = 1.0
    scoop_effort: float = 1.0


class FreedriveAborted(RuntimeError):
    """The session ended without an episode (its frames, if any, are in ``frames_path``)."""

    def __init__(self, message: str, frames_path: Path | None = None) -> None:
        super().__init__(message if frames_path is None else f"{message} (frames so far: {frames_path})")
        self.frames_path = frames_path


@dataclass
class FreedriveSession:
    """One freedrive demonstration of the object seen (``frame`` and ``cloud_world_m`` from
    the cell's depth camera), recorded from ``arm`` and ``hand`` with keys from ``keys``.
    ``clock``/``sleep`` pace the recording (the host's by default)."""

    arm: FreedriveArm
    hand: ScoopHand
    keys: KeySource
    object_name: str
    shape_class: str | None
    frame: ObjectFrame
    cloud_world_m: np.ndarray
    settings: FreedriveSettings = field(default_factory=FreedriveSettings)
    clock: Callable[[], float] = time.monotonic
    sleep: Callable[[float], None] = time.sleep
    log: list[dict[str, object]] = field(default_factory=list)

    def run(self, aborted_dir: Path) -> Episode | None:
        """Record until ``y``/``n`` (the episode), ``q`` before ``c`` (None) or an error
        (``FreedriveAborted``, the frames saved in ``aborted_dir``); teach mode ends whatever
        happens."""
        rec = FrameRecorder(self.arm.tcp_pose, self.hand.state, self.clock)
        pressed = _key_queue(self.keys)
        t0 = self.clock()
        held: bool | None = None
        try:
            self.arm.start_freedrive()
            rec.mark_reach_start()
            while held is None:
                if self.clock() - t0 > self.settings.timeout_s:
                    raise TimeoutError(f"no y or n within {self.settings.timeout_s:.0f} s")
                key = _due_key(pressed, self.clock() - t0)
                if key is not None:
                    self.log.append({"t_s": round(self.clock() - t0, 3), "key": key})
                    held = self._on_key(key, rec)
                    if held is None and key == "q":
                        return None
                rec.sample()
                self.sleep(1.0 / self.settings.rate_hz)
        except (Exception, KeyboardInterrupt) as e:
            path = _save_frames(rec, aborted_dir)
            raise FreedriveAborted(f"the freedrive session ended: {e}", path) from e
        finally:
            with contextlib.suppress(Exception):
                self.arm.end_freedrive()
            close_keys = getattr(self.keys, "close", None)  # a terminal's mode restored
            if close_keys is not None:
                close_keys()
        rec.stop()
        return self._episode(rec, held)

    def _on_key(self, key: str, rec: FrameRecorder) -> bool | None:
        """What a key does now (module doc); the outcome once ``y`` or ``n`` ends the episode."""
        if key == "c" and rec.pregrasp_frame is None:
            rec.mark()
            self.arm.end_freedrive()  # hold the pose while the hand closes
            self.hand.flex_fingers(self.settings.flex_effort)
            self.hand.close_scoop(self.settings.scoop_effort)
            self.arm.start_freedrive()  # the operator lifts and carries
        elif key in "yn" and rec.pregrasp_frame is not None:
            return key == "y"
        elif key == "q" and rec.pregrasp_frame is not None:
            return False  # given up after closing: the attempt is written, not held
        return None

    def _episode(self, rec: FrameRecorder, held: bool) -> Episode:
        """The recorded frames as a dataset episode (source ``freedrive``)."""
        assert rec.pregrasp_frame is not None
        t, state = rec.arrays()
        k = rec.pregrasp_frame
        T_world_hand = np.eye(4)
        T_world_hand[:3, :3] = Rotation.from_quat(state[k, 3:7]).as_matrix()
        T_world_hand[:3, 3] = state[k, :3]
        T_world_object = self.frame.T_world_object
        p = pose_vector(
            np.linalg.inv(T_world_object) @ T_world_hand, (float(state[k, 7]), float(state[k, 8]))
        )
        return Episode(
            object=self.object_name,
            shape_class=self.shape_class,
            source="freedrive",
            user=self.settings.operator,
            strategy=None,
            held=held,
            timestamps_s=t,
            state=state,
            pregrasp_frame=k,
            T_world_object=T_world_object,
            lwh_m=self.frame.lwh_m,
            pregrasp=p,
            cloud_world_m=np.asarray(self.cloud_world_m, dtype=np.float32),
            reach_start_frame=rec.reach_start_frame,
        )


def _key_queue(keys: KeySource) -> queue.Queue[tuple[float, str]]:
    """The keys as they come, read on a thread of their own (a terminal's read blocks; the
    recording must not)."""
    q: queue.Queue[tuple[float, str]] = queue.Queue()

    def pump() -> None:
        for t_s, key in keys.presses():
            if key in FREEDRIVE_KEYS:
                q.put((t_s, key))

    threading.Thread(target=pump, name="freedrive-keys", daemon=True).start()
    return q


def _due_key(pressed: queue.Queue[tuple[float, str]], elapsed_s: float) -> str | None:
    """The next key whose time (s from the start) has come, if any (a replayed file's keys
    wait for their time; a live key's time is when it was pressed)."""
    with pressed.mutex:
        if pressed.queue and pressed.queue[0][0] <= elapsed_s:
            return pressed.queue.popleft()[1]
    return None


def _save_frames(rec: FrameRecorder, directory: Path) -> Path | None:
    """The frames recorded so far, saved as ``aborted_frames_<date-time>.npz`` (times s,
    states, the pre-grasp frame or −1); None when there are none."""
    t, state = rec.arrays()
    if not len(t):
        return None
    directory.mkdir(parents=True, exist_ok=True)
    path = directory / f"aborted_frames_{time.strftime('%Y%m%d-%H%M%S')}.npz"
    np.savez(
        path,
        timestamps_s=t,
        state=state,
        pregrasp_frame=rec.pregrasp_frame if rec.pregrasp_frame is not None else -1,
    )
    return path
