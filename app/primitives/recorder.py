"""The recorder of a demonstration's frames (and of where its reach began and where the
fingers closed): at a fixed rate, the TCP pose in the world and the
hand's motors (dovetails, mean flexion, scoop), as the dataset's ``observation.state``
(``app.primitives.dataset.STATE_NAMES``). A simulated cell calls ``sample`` from its world's
step hook; a real one from its control loop (the freedrive recorder)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.devices.interfaces import ScoopHandState


class FrameRecorder:
    """Frames of (time (s), state (11,)) read from ``tcp_pose`` (T_world_tcp, 4×4) and
    ``hand_state``; ``mark()`` notes the frame where the fingers close (the pre-grasp)."""

    def __init__(
        self,
        tcp_pose: Callable[[], np.ndarray],
        hand_state: Callable[[], ScoopHandState],
        clock: Callable[[], float],
    ) -> None:
        self._tcp, self._hand, self._clock = tcp_pose, hand_state, clock
        self.times_s: list[float] = []
        self.states: list[np.ndarray] = []
        self.pregrasp_frame: int | None = None
        self.reach_start_frame = 0
        self.recording = True

    def sample(self) -> None:
        """Take one frame (nothing once ``stop`` was called)."""
        if not self.recording:
            return
        T = self._tcp()
        h = self._hand()
        q = Rotation.from_matrix(T[:3, :3]).as_quat()
        self.states.append(
            np.array(
                [*T[:3, 3], *q, h.dovetail_rad[0], h.dovetail_rad[1], float(np.mean(h.flex_rad)), h.scoop_rad]
            )
        )
        self.times_s.append(self._clock())

    def mark_reach_start(self) -> None:
        """The reach begins now (the frames before it brought the hand to where it starts)."""
        self.sample()
        self.reach_start_frame = len(self.states) - 1

    def mark(self) -> None:
        """The fingers close now (or the chosen path ends, for a tall object the fingers were
        curled for): the last frame is the pre-grasp."""
        self.sample()
        self.pregrasp_frame = len(self.states) - 1

    def stop(self) -> None:
        """Stop taking frames."""
        self.recording = False

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """Times from the first frame (n,) and states (n, 11)."""
        t = np.asarray(self.times_s, dtype=float)
        return (t - t[0] if len(t) else t), np.asarray(self.states, dtype=float).reshape(-1, 11)
