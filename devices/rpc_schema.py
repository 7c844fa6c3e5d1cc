"""The RPC verbs of each device kind: their argument models (validated on the node before
anything moves) and whether a call is a long motion or a quick read.

A request is JSON ``{"args": {...}}`` on key ``.../dev/<name>/rpc/<method>``. A reply is
``{"ok": true, "result": ...}`` or ``{"ok": false, "error": {"kind": ..., "message": ...}}``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Annotated, Literal

import numpy as np
from pydantic import AfterValidator, BaseModel, ConfigDict, Field

DeviceKind = Literal["arm", "gripper", "camera", "ft", "scoop_hand", "depth_camera"]


def _finite(v: float) -> float:
    if not math.isfinite(v):
        raise ValueError("must be a finite number")
    return v


Finite = Annotated[float, AfterValidator(_finite)]


def _rigid(m: list[list[float]]) -> list[list[float]]:
    a = np.asarray(m, dtype=float)
    if a.shape != (4, 4):
        raise ValueError("must be a 4x4 matrix")
    R = a[:3, :3]
    if (
        not np.allclose(R @ R.T, np.eye(3), atol=1e-4)
        or np.linalg.det(R) < 0.999
        or not np.allclose(a[3], [0, 0, 0, 1])
    ):
        raise ValueError("must be a rigid transform (orthonormal rotation, last row 0 0 0 1)")
    return m


Pose4x4 = Annotated[list[list[Finite]], AfterValidator(_rigid)]


class Args(BaseModel):
    """Base of every argument model: unknown fields are refused."""

    model_config = ConfigDict(extra="forbid")


class NoArgs(Args):
    pass


class MoveJointsArgs(Args):
    q_rad: Annotated[list[Finite], Field(min_length=1, max_length=12)]
    speed_scale: Annotated[float, Field(gt=0.0, le=1.0)] = 1.0


class MoveToPoseArgs(Args):
    T_world_tcp: Pose4x4
    speed_scale: Annotated[float, Field(gt=0.0, le=1.0)] = 1.0


class MoveLinearArgs(Args):
    T_world_tcp: Pose4x4
    speed_m_s: Annotated[float, Field(gt=0.0, le=5.0)] | None = None


class GuardedMoveArgs(Args):
    T_world_tcp: Pose4x4
    force_threshold_n: Annotated[float, Field(gt=0.0, le=500.0)]
    speed_m_s: Annotated[float, Field(gt=0.0, le=5.0)] | None = None


class ForceMoveArgs(Args):
    T_world_tcp: Pose4x4
    normal_world: Annotated[list[Finite], Field(min_length=3, max_length=3)]
    force_n: Annotated[float, Field(gt=0.0, le=200.0)]
    speed_m_s: Annotated[float, Field(gt=0.0, le=0.5)] | None = None
    stop_force_n: Annotated[float, Field(gt=0.0, le=500.0)] | None = None


class OpenArgs(Args):
    opening_m: Annotated[float, Field(ge=0.0, le=0.5)]
    wait: bool = True


class CloseArgs(Args):
    effort: Annotated[float, Field(gt=0.0, le=1.0)] = 1.0
    wait: bool = True


class DovetailArgs(Args):
    theta_r_rad: Annotated[float, Field(ge=-math.pi, le=math.pi)]
    theta_l_rad: Annotated[float, Field(ge=-math.pi, le=math.pi)]
    wait: bool = True


class EffortArgs(Args):
    effort: Annotated[float, Field(gt=0.0, le=1.0)] = 1.0
    wait: bool = True


class WaitArgs(Args):
    wait: bool = True


@dataclass(frozen=True)
class Verb:
    """One RPC verb: its argument model, whether it is a long motion (served one at a time on
    the motion worker, cancellable by ``stop``), and whether it takes long enough (a render) to
    need a worker instead of being answered at once."""

    args: type[Args]
    motion: bool = False
    slow: bool = False


VERBS: dict[DeviceKind, dict[str, Verb]] = {
    "arm": {
        "joint_state": Verb(NoArgs),
        "tcp_pose": Verb(NoArgs),
        "wrench": Verb(NoArgs),
        "move_joints": Verb(MoveJointsArgs, motion=True),
        "move_to_pose": Verb(MoveToPoseArgs, motion=True),
        "move_linear": Verb(MoveLinearArgs, motion=True),
        "guarded_move_linear": Verb(GuardedMoveArgs, motion=True),
        "force_move_linear": Verb(ForceMoveArgs, motion=True),
        "stop": Verb(NoArgs),
        "ping": Verb(NoArgs),
        "health": Verb(NoArgs, slow=True),
    },
    "gripper": {
        "state": Verb(NoArgs),
        "open": Verb(OpenArgs, motion=True),
        "close": Verb(CloseArgs, motion=True),
        "stop": Verb(NoArgs),
        "ping": Verb(NoArgs),
        "health": Verb(NoArgs, slow=True),
    },
    "camera": {
        "intrinsics": Verb(NoArgs),
        "read": Verb(NoArgs, slow=True),
        "ping": Verb(NoArgs),
        "health": Verb(NoArgs, slow=True),
    },
    "ft": {
        "wrench": Verb(NoArgs),
        "zero": Verb(NoArgs),
        "ping": Verb(NoArgs),
        "health": Verb(NoArgs, slow=True),
    },
    "scoop_hand": {
        "state": Verb(NoArgs),
        "set_dovetails": Verb(DovetailArgs, motion=True),
        "flex_fingers": Verb(EffortArgs, motion=True),
        "extend_fingers": Verb(WaitArgs, motion=True),
        "close_scoop": Verb(EffortArgs, motion=True),
        "open_scoop": Verb(WaitArgs, motion=True),
        "stop": Verb(NoArgs),
        "ping": Verb(NoArgs),
        "health": Verb(NoArgs, slow=True),
    },
    "depth_camera": {
        "intrinsics": Verb(NoArgs),
        "read_rgbd": Verb(NoArgs, slow=True),
        "ping": Verb(NoArgs),
        "health": Verb(NoArgs, slow=True),
    },
}

# The state each node publishes periodically: the verb whose result is the state.
STATE_VERB: dict[DeviceKind, str | None] = {
    "arm": "joint_state",
    "gripper": "state",
    "camera": None,
    "ft": "wrench",
    "scoop_hand": "state",
    "depth_camera": None,
}
