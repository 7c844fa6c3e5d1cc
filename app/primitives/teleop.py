"""Teleoperated demonstrations (thesis ch. 4.2.1's kinesthetic guidance, in simulation): an
operator moves the hand with keys — in the PyBullet GUI, or replayed headless from the input
file a session wrote — and presses ``c`` to close the fingers there. As a ``GraspChooser`` it
drives the arm itself while the grasp is in ``choose`` and hands the executor the pose where
the operator closed (the executor then flexes, closes the scoop, lifts, levels and carries).

Keys (each one step; translations in the world frame, turns about the hand's own axes):
``w``/``s`` ±x, ``a``/``d`` ±y, ``r``/``f`` ±z (1 cm); ``i``/``k`` pitch, ``j``/``l`` yaw,
``u``/``o`` roll (5°); ``z``/``x`` both dovetails in/out (10°); ``c`` close; ``q`` give up.
An input file is JSON lines ``{"t_s": seconds since the start, "key": "w"}``."""

from __future__ import annotations

import contextlib
import json
import math
import os
import sys
import time
from collections.abc import Callable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, TextIO

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.devices.errors import MotionRejected
from scoopcell.devices.interfaces import Arm, ScoopHand
from scoopcell.planners.primitives.choice import GraspChoice, NoPrimitive
from scoopcell.planners.primitives.object_model import ObjectFrame

STEP_M = 0.01
TURN_RAD = math.radians(5.0)
DOVETAIL_STEP_RAD = math.radians(10.0)
MOVES = {"w": (0, 1), "s": (0, -1), "a": (1, 1), "d": (1, -1), "r": (2, 1), "f": (2, -1)}
TURNS = {"u": (0, 1), "o": (0, -1), "i": (1, 1), "k": (1, -1), "j": (2, 1), "l": (2, -1)}
KEYS = frozenset({*MOVES, *TURNS, "z", "x", "c", "q"})


class KeySource(Protocol):
    """Where the operator's keys come from: an iterator of (time s, key)."""

    def presses(self) -> Iterator[tuple[float, str]]:
        """Each key pressed, with its time (s), as it comes."""
        ...


@dataclass
class FileKeys:
    """The keys of an input file, in order (each one of ``allowed``)."""

    path: Path
    allowed: frozenset[str] = KEYS

    def presses(self) -> Iterator[tuple[float, str]]:
        """Each line's (t_s, key); a bad line is a ValueError naming the file and the line."""
        for n, line in enumerate(self.path.read_text(encoding="utf-8").splitlines(), 1):
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
                t, key = float(rec["t_s"]), str(rec["key"])
            except (ValueError, KeyError, TypeError) as e:
                raise ValueError(
                    f"{self.path}: line {n}: expected {{'t_s': number, 'key': str}} ({e})"
                ) from None
            if key not in self.allowed:
                raise ValueError(
                    f"{self.path}: line {n}: unknown key {key!r} (keys: {''.join(sorted(self.allowed))})"
                )
            yield t, key


@dataclass
class TerminalKeys:
    """Keys typed on a terminal (``stream``: stdin by default), one at a time without Enter
    (cbreak mode, restored when the iteration ends or ``close`` is called), lower-cased, with
    their time (s) since the first was asked for."""

    stream: TextIO = field(default_factory=lambda: sys.stdin)
    _saved: tuple[int, list[Any]] | None = field(default=None, init=False, repr=False)

    def presses(self) -> Iterator[tuple[float, str]]:
        """Each key as it is typed, until the stream ends."""
        import termios
        import tty

        fd = self.stream.fileno()
        self._saved = (fd, termios.tcgetattr(fd))
        t0 = time.monotonic()
        try:
            tty.setcbreak(fd)
            while ch := os.read(fd, 1).decode("utf-8", "replace"):
                yield time.monotonic() - t0, ch.lower()
        finally:
            self.close()

    def close(self) -> None:
        """The terminal's mode as it was (a reader blocked on a thread of its own never reaches
        its own ``finally`` before the process ends)."""
        import termios

        if self._saved is not None:
            fd, mode = self._saved
            self._saved = None
            termios.tcsetattr(fd, termios.TCSADRAIN, mode)


@dataclass
class TeleopChooser:
    """A ``GraspChooser`` that lets the operator (``source``) drive ``arm`` and ``hand``; the
    keys it obeyed are in ``log`` (an input file's lines), ``clock`` stamps them."""

    arm: Arm
    hand: ScoopHand
    source: KeySource
    clock: Callable[[], float]
    max_dovetail_rad: float = 2.0
    log: list[dict[str, object]] = field(default_factory=list)

    def _step(self, key: str, dovetail: float) -> float:
        T = self.arm.tcp_pose()
        if key in MOVES:
            axis, sign = MOVES[key]
            T[axis, 3] += sign * STEP_M
        elif key in TURNS:
            axis, sign = TURNS[key]
            T[:3, :3] = T[:3, :3] @ Rotation.from_rotvec(np.eye(3)[axis] * sign * TURN_RAD).as_matrix()
        else:
            dovetail = float(
                np.clip(dovetail + (1 if key == "z" else -1) * DOVETAIL_STEP_RAD, 0.0, self.max_dovetail_rad)
            )
            self.hand.set_dovetails(-dovetail, dovetail)
            return dovetail
        with contextlib.suppress(MotionRejected):  # refused (reach, limits, a collision): try another
            if key in TURNS:
                self.arm.move_to_pose(T, 0.3)  # a turn in place: no straight line to follow
            else:
                self.arm.move_linear(T, 0.1)
        return dovetail

    def choose(
        self, frame: ObjectFrame, points_world_m: np.ndarray, primitive_index: int | None
    ) -> GraspChoice:
        """Obey keys until ``c`` (the grasp is where the hand is) or ``q`` (NoPrimitive)."""
        t0 = self.clock()
        dovetail = 0.0
        for _, key in self.source.presses():
            self.log.append({"t_s": round(self.clock() - t0, 4), "key": key})
            if key == "q":
                break
            if key == "c":
                T = self.arm.tcp_pose()
                return GraspChoice(T, (-dovetail, dovetail), T[None], "operator", "teleop", "teleop")
            dovetail = self._step(key, dovetail)
        raise NoPrimitive("the operator gave up (q, or the input ended without c)")
