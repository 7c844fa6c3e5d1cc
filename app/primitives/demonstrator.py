"""A synthetic demonstrator for the primitives of thesis ch. 4: simulated "users" who grasp an
object with the Soft ScoopGripper the way the thesis's users did — from its upper part with the
scoop inclined (strategy A), with the scoop under it (B), or with the hand rolled onto its side
(C, for tall objects) — from several approach directions, each with a style of their own.

This is not a human. A user here is a template of each strategy (where the scoop's tip goes
relative to the object's box, how much the scoop is inclined) plus per-user style: a bias and
noise on that placement, how far back and how high the reach starts, and a minimum-jerk reach
with a smooth random deviation (the deviation vanishes at both ends). The demonstration is kept
only if the physics says the object was held at the drop-off; the learner never sees the
templates, only the kept pre-grasps and paths."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
from scoopcell.planners.primitives.choice import GraspChoice, NoPrimitive
from scoopcell.planners.primitives.object_model import ObjectFrame
from scoopcell.planners.primitives.pregrasp import hand_pose

_SSG = SoftScoopGripperSpec()  # the hand the synthetic users demonstrate with, as specified
SCOOP_LENGTH_M = _SSG.scoop_length_m  # its scoop's length sets the templates' reach
FINGER_UNDERSIDE_M = _SSG.palm_height_m  # its extended fingers' underside above the scoop
STRATEGIES = ("A", "B", "C")


@dataclass(frozen=True)
class UserStyle:
    """One synthetic user's style: biases and noise of the pre-grasp (m, rad), the reach's
    start (m back along the approach and up), and the amplitude of the reach's deviation (m)."""

    name: str
    insert_bias: float  # of the templates' insertion under or against the object (fraction)
    pitch_bias_rad: float
    position_noise_m: float
    angle_noise_rad: float
    start_back_m: float
    start_up_m: float
    wobble_m: float

    @classmethod
    def sample(cls, name: str, rng: np.random.Generator) -> UserStyle:
        """A user drawn from the ranges of the module doc."""
        return cls(
            name=name,
            insert_bias=float(rng.uniform(-0.15, 0.15)),
            pitch_bias_rad=float(rng.normal(0.0, math.radians(3.0))),
            position_noise_m=float(rng.uniform(0.002, 0.006)),
            angle_noise_rad=float(rng.uniform(math.radians(1.0), math.radians(4.0))),
            start_back_m=float(rng.uniform(0.06, 0.14)),
            start_up_m=float(rng.uniform(0.06, 0.12)),
            wobble_m=float(rng.uniform(0.005, 0.02)),
        )


def applicable(strategy: str, lwh_m: np.ndarray) -> bool:
    """Whether a user would try ``strategy`` on a box [l, w, h]: A on anything the extended
    fingers pass over (lower than their underside above the scoop: on the five training
    objects taller than that, 1 of 40 strategy-A attempts held), B on anything, C on objects
    taller than twice their narrow side and than 15 cm (a hand on its side needs room under
    its wrist)."""
    length, _, h = (float(v) for v in lwh_m)
    if strategy == "A":
        return h < FINGER_UNDERSIDE_M
    if strategy == "C":
        return h > max(0.15, 2 * length)
    return strategy == "B"


def template_pregrasp(
    strategy: str, lwh_m: np.ndarray, phi_rad: float, style: UserStyle, rng: np.random.Generator
) -> np.ndarray:
    """The pre-grasp p (``planners.primitives.pregrasp``) a user aims at for ``strategy``,
    approaching along the direction ``phi_rad`` of the object frame."""
    length, w, h = (float(v) for v in lwh_m)
    u = np.array([math.cos(phi_rad), math.sin(phi_rad)])
    v = np.array([-u[1], u[0]])
    depth = abs(u[0]) * length + abs(u[1]) * w  # the object's extent along the approach
    across = abs(v[0]) * length + abs(v[1]) * w
    L = SCOOP_LENGTH_M
    roll = 0.0
    if strategy == "B":  # the scoop nearly flat, its tip under the object
        pitch = math.radians(11.0) + style.pitch_bias_rad
        tip = -depth / 2 + min(
            (1.0 + style.insert_bias) * depth + 0.01, 0.7 * L
        )  # under it all, or most of the scoop
        along, lateral, z = (
            tip - L / 2 * math.cos(pitch),
            0.0,
            L / 2 * math.sin(pitch) - 0.003,
        )  # into the mat
    elif strategy == "A":  # steep, the tip under the object's near foot, the fingers over its top
        pitch = math.radians(40.0) + 2 * style.pitch_bias_rad
        tip = -depth / 2 + (0.2 + style.insert_bias) * depth
        along, lateral, z = tip - L / 2 * math.cos(pitch), 0.0, L / 2 * math.sin(pitch) - 0.003
    elif strategy == "C":  # rolled onto its side: the scoop beside the object, the fingers round it
        pitch, roll = style.pitch_bias_rad, math.radians(90.0)
        along = style.insert_bias * 0.03
        lateral = across / 2 + 0.004
        z = 0.5 * h
    else:
        raise NoPrimitive(f"no strategy {strategy!r}")
    xy = along * u + lateral * v + rng.normal(0.0, style.position_noise_m, 2)
    z += float(rng.normal(0.0, style.position_noise_m / 2))
    angles = np.array([phi_rad, roll, pitch]) + rng.normal(0.0, style.angle_noise_rad, 3)
    dovetails = rng.normal(0.0, style.angle_noise_rad, 2)
    return np.array([xy[0], xy[1], z, *angles, *dovetails])


def minimum_jerk(s: np.ndarray) -> np.ndarray:
    """The minimum-jerk blend 10s³ − 15s⁴ + 6s⁵ of s in [0, 1]."""
    return np.asarray(10 * s**3 - 15 * s**4 + 6 * s**5)


def reach_path(
    T_world_pregrasp: np.ndarray, style: UserStyle, rng: np.random.Generator, n: int = 40
) -> np.ndarray:
    """A user's reach (n, 4, 4): from ``start_back_m`` behind the pre-grasp along the scoop's
    heading and ``start_up_m`` above, to a point 5 cm before it at its height (the scoop lined
    up), then in; each leg minimum-jerk, the first with a smooth deviation that vanishes at its
    ends. Orientation: from level to the pre-grasp's along the first leg."""
    T_pre = np.asarray(T_world_pregrasp)
    heading = T_pre[:3, 0].copy()
    heading[2] = 0.0
    if np.linalg.norm(heading) < 0.2:  # a hand on its side: its z is horizontal
        heading = -T_pre[:3, 2].copy()
        heading[2] = 0.0
    heading /= np.linalg.norm(heading)
    via = T_pre[:3, 3] - 0.05 * heading
    start = via - style.start_back_m * heading + np.array([0.0, 0.0, style.start_up_m])
    yaw = math.atan2(heading[1], heading[0])
    rots = Rotation.concatenate([Rotation.from_euler("z", yaw), Rotation.from_matrix(T_pre[:3, :3])])
    slerp = Slerp([0.0, 1.0], rots)
    n1 = int(n * 0.7)
    s1 = minimum_jerk(np.linspace(0.0, 1.0, n1))
    bump = np.sin(np.pi * np.linspace(0.0, 1.0, n1))[:, None] * rng.normal(0.0, style.wobble_m, 3)[None]
    leg1 = start[None] + s1[:, None] * (via - start)[None] + bump
    s2 = minimum_jerk(np.linspace(0.0, 1.0, n - n1 + 1))[1:]
    leg2 = via[None] + s2[:, None] * (T_pre[:3, 3] - via)[None]
    R = np.concatenate([slerp(s1).as_matrix(), np.repeat(T_pre[None, :3, :3], len(s2), 0)])
    out = np.tile(np.eye(4), (n, 1, 1))
    out[:, :3, :3] = R
    out[:, :3, 3] = np.vstack([leg1, leg2])
    out[-1] = T_pre
    return out


class SyntheticUser:
    """A ``GraspChooser`` that grasps as one synthetic user would from one approach direction
    (``phi_rad`` in the object frame) with ``strategy``, or (None) with one drawn from those
    the user would try on the box seen."""

    def __init__(self, style: UserStyle, strategy: str | None, phi_rad: float, seed: int) -> None:
        self.style, self.strategy, self.phi_rad = style, strategy, phi_rad
        self.rng = np.random.default_rng(seed)
        self.pregrasp: np.ndarray | None = None

    def choose(
        self, frame: ObjectFrame, points_world_m: np.ndarray, primitive_index: int | None
    ) -> GraspChoice:
        """The user's grasp of the perceived object (``primitive_index`` is not asked of a user)."""
        if self.strategy is None:
            self.strategy = str(self.rng.choice([s for s in STRATEGIES if applicable(s, frame.lwh_m)]))
        if not applicable(self.strategy, frame.lwh_m):
            raise NoPrimitive(
                f"a user would not try strategy {self.strategy} on a box {frame.lwh_m.round(3)}"
            )
        p = template_pregrasp(self.strategy, frame.lwh_m, self.phi_rad, self.style, self.rng)
        self.pregrasp = p
        T_object_hand, dovetails = hand_pose(p)
        T_pre = frame.T_world_object @ T_object_hand
        return GraspChoice(
            T_pre,
            dovetails,
            reach_path(T_pre, self.style, self.rng),
            self.strategy,
            "demonstration",
            self.style.name,
        )
