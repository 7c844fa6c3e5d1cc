"""JSON encoding of the device messages: dataclasses with numpy arrays to plain JSON and back."""

from __future__ import annotations

import json
from typing import Any

import numpy as np

from scoopcell.devices.interfaces import (
    CameraIntrinsics,
    GripperState,
    JointState,
    MoveResult,
    ScoopHandState,
    Wrench,
)


def to_jsonable(obj: Any) -> Any:
    """Plain-JSON form of a message (arrays → lists, dataclasses → dicts, tuples → lists)."""
    if obj is None or isinstance(obj, bool | int | float | str):
        return obj
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    if isinstance(obj, dict):
        return {k: to_jsonable(v) for k, v in obj.items()}
    if isinstance(obj, list | tuple):
        return [to_jsonable(v) for v in obj]
    if hasattr(obj, "__dataclass_fields__"):
        return {k: to_jsonable(getattr(obj, k)) for k in obj.__dataclass_fields__}
    raise TypeError(f"cannot encode {type(obj).__name__}")


def _json_default(obj: Any) -> Any:
    """What ``json`` cannot encode itself: arrays, numpy scalars, dataclasses."""
    if isinstance(obj, np.ndarray):
        return obj.tolist()
    if isinstance(obj, np.generic):
        return obj.item()
    if hasattr(obj, "__dataclass_fields__"):
        return {k: getattr(obj, k) for k in obj.__dataclass_fields__}
    raise TypeError(f"cannot encode {type(obj).__name__}")


_ENCODER = json.JSONEncoder(default=_json_default)  # made once: json.dumps(default=...) builds one per call


def dumps(obj: Any) -> bytes:
    """A message as JSON bytes, as ``json.dumps(to_jsonable(obj))`` gives but in json's C
    encoder (arrays and dataclasses through its ``default`` hook): the RPC path's encoder."""
    return _ENCODER.encode(obj).encode()


def wrench_from(d: dict[str, Any]) -> Wrench:
    return Wrench(np.asarray(d["force_n"], float), np.asarray(d["torque_nm"], float), float(d["stamp_s"]))


def joint_state_from(d: dict[str, Any]) -> JointState:
    return JointState(
        np.asarray(d["q_rad"], float),
        np.asarray(d["qd_rad_s"], float),
        np.asarray(d["effort_nm"], float),
        float(d["stamp_s"]),
    )


def move_result_from(d: dict[str, Any]) -> MoveResult:
    return MoveResult(
        status=d["status"],
        duration_s=float(d["duration_s"]),
        q_rad=np.asarray(d["q_rad"], float),
        T_world_tcp=np.asarray(d["T_world_tcp"], float),
        wrench=wrench_from(d["wrench"]) if d.get("wrench") else None,
    )


def gripper_state_from(d: dict[str, Any]) -> GripperState:
    return GripperState(
        motor_position_rad=tuple(float(x) for x in d["motor_position_rad"]),
        motor_load=tuple(float(x) for x in d["motor_load"]),
        opening_m=float(d["opening_m"]),
        moving=bool(d["moving"]),
        stamp_s=float(d["stamp_s"]),
    )


def intrinsics_from(d: dict[str, Any]) -> CameraIntrinsics:
    return CameraIntrinsics(
        width_px=int(d["width_px"]),
        height_px=int(d["height_px"]),
        fx_px=float(d["fx_px"]),
        fy_px=float(d["fy_px"]),
        cx_px=float(d["cx_px"]),
        cy_px=float(d["cy_px"]),
        distortion=tuple(float(x) for x in d.get("distortion", (0, 0, 0, 0, 0))),
    )


def scoop_hand_state_from(d: dict[str, Any]) -> ScoopHandState:
    return ScoopHandState(
        dovetail_rad=(float(d["dovetail_rad"][0]), float(d["dovetail_rad"][1])),
        flex_rad=(float(d["flex_rad"][0]), float(d["flex_rad"][1])),
        scoop_rad=float(d["scoop_rad"]),
        load=tuple(float(x) for x in d["load"]),  # type: ignore[arg-type]
        moving=bool(d["moving"]),
        stamp_s=float(d["stamp_s"]),
    )
