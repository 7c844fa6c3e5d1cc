"""Zenoh clients of the device nodes; each implements the same Protocol as its backend, so a
behavior cannot tell whether it holds a sim backend, a real driver or one of these.

Every call has a timeout. A client watches its device's liveliness token: when the token goes
(the node died, or its peer's lease ran out) every call in flight and every later call raises
``DeviceLost``, until the token comes back.
"""

from __future__ import annotations

import contextlib
import io
import json
import threading
from collections.abc import Callable
from typing import Any

import cv2
import numpy as np
import zenoh

from scoopcell.devices.codec import (
    dumps,
    gripper_state_from,
    intrinsics_from,
    joint_state_from,
    move_result_from,
    scoop_hand_state_from,
    wrench_from,
)
from scoopcell.devices.errors import DeviceError, DeviceLost, DeviceTimeout, error_from_reply
from scoopcell.devices.interfaces import (
    CameraIntrinsics,
    Frame,
    GripperState,
    JointState,
    MoveResult,
    RgbdFrame,
    ScoopHandState,
    Wrench,
)
from scoopcell.devices.zenoh_node import device_prefix


class DeviceClient:
    """The RPC and presence plumbing shared by every device client."""

    def __init__(
        self,
        session: zenoh.Session,
        cell_id: str,
        name: str,
        call_timeout_s: float = 2.0,
        motion_timeout_s: float = 600.0,
        lost_grace_s: float = 1.0,
    ) -> None:
        self.session, self.name = session, name
        self.prefix = device_prefix(cell_id, name)
        self.call_timeout_s = call_timeout_s
        self.motion_timeout_s = motion_timeout_s
        self.lost_grace_s = lost_grace_s
        self._alive = threading.Event()
        self._lost = threading.Event()
        self._in_flight: set[zenoh.CancellationToken] = set()
        self._in_flight_lock = threading.Lock()
        self._presence = session.liveliness().declare_subscriber(
            f"{self.prefix}/alive", self._on_presence, history=True
        )

    def _on_presence(self, sample: zenoh.Sample) -> None:
        if sample.kind == zenoh.SampleKind.PUT:
            self._lost.clear()
            self._alive.set()
        else:
            self._alive.clear()
            self._lost.set()
            with self._in_flight_lock:
                for token in self._in_flight:
                    token.cancel()  # calls in flight end at once and raise DeviceLost

    @property
    def alive(self) -> bool:
        """Whether the device's presence token is currently seen."""
        return self._alive.is_set()

    def wait_alive(self, timeout_s: float = 5.0) -> bool:
        """Block until the device is present (True) or the timeout passes (False)."""
        return self._alive.wait(timeout_s)

    def _request(
        self, verb: str, args: dict[str, Any] | None, timeout_s: float, long_call: bool = False
    ) -> tuple[bytes, bytes | None]:
        if not self._alive.is_set():
            raise DeviceLost(f"{self.name} is not present (no liveliness token)")
        token = zenoh.CancellationToken()
        with self._in_flight_lock:
            self._in_flight.add(token)
        try:
            replies = self._get(verb, args, timeout_s, long_call, token)
        except zenoh.ZError as e:
            # The presence watcher cancelled this call before it went out: the device is gone.
            if self._lost.is_set() or not self._alive.is_set():
                raise DeviceLost(f"{self.name} vanished during {verb}") from None
            raise DeviceError(f"{self.name}.{verb}: zenoh refused the query: {e}") from None
        finally:
            with self._in_flight_lock:
                self._in_flight.discard(token)
        if not replies:
            # A dead peer can end the query before its presence token's loss arrives: give the
            # loss the lease time to show up before calling it a timeout.
            if self._lost.wait(self.lost_grace_s):
                raise DeviceLost(f"{self.name} vanished during {verb}")
            raise DeviceTimeout(f"{self.name}.{verb}: no reply in {timeout_s:.1f} s")
        r = replies[0]
        ok = r.ok
        if ok is None:
            raise DeviceError(
                f"{self.name}.{verb}: zenoh error reply: {r.err.payload.to_string() if r.err else '?'}"
            )
        attachment = ok.attachment
        return ok.payload.to_bytes(), (attachment.to_bytes() if attachment is not None else None)

    def _get(
        self,
        verb: str,
        args: dict[str, Any] | None,
        timeout_s: float,
        long_call: bool,
        token: zenoh.CancellationToken,
    ) -> list[zenoh.Reply]:
        payload = dumps({"args": args}) if args else None  # no arguments: no payload to send
        key = f"{self.prefix}/rpc/{verb}"
        if long_call:
            # A motion: wait on an Event, which leaves the GIL to the threads doing the work
            # (in-process sim nodes step physics meanwhile). Ends on the reply, zenoh's
            # timeout, or a cancel by the presence watcher.
            replies: list[zenoh.Reply] = []
            done = threading.Event()
            self.session.get(
                key,
                zenoh.handlers.Callback(replies.append, drop=done.set),
                payload=payload,
                timeout=timeout_s,
                cancellation_token=token,
            )
            done.wait(timeout_s + 1.0)
        else:
            # A quick call: block in zenoh's own channel for the first reply (an RPC has one;
            # not waiting for the query's final message is the cheapest round trip). A closed
            # empty channel (timeout, no queryable, cancelled) is no reply.
            handler = self.session.get(key, payload=payload, timeout=timeout_s, cancellation_token=token)
            try:
                replies = [handler.recv()]
            except zenoh.ZError:
                replies = []
        return replies

    def call(self, verb: str, args: dict[str, Any] | None = None, motion: bool = False) -> Any:
        """Call ``verb`` with JSON ``args``; returns the result or raises the typed error."""
        body, _ = self._request(
            verb, args, self.motion_timeout_s if motion else self.call_timeout_s, long_call=motion
        )
        msg = json.loads(body)
        if not msg.get("ok"):
            err = msg.get("error") or {}
            raise error_from_reply(str(err.get("kind", "DeviceError")), str(err.get("message", "")))
        return msg.get("result")

    def binary_call(self, verb: str) -> tuple[bytes, bytes]:
        """A call whose reply is binary (an image) with JSON metadata as the attachment; an
        error reply (JSON, no attachment) is raised as its error."""
        body, meta = self._request(verb, None, self.call_timeout_s)
        if meta is None:
            err = json.loads(body).get("error") or {}
            raise error_from_reply(str(err.get("kind", "DeviceError")), str(err.get("message", "")))
        return body, meta

    def health(self) -> str | None:
        """Ask the node now what is wrong with its device (None when it is well)."""
        reply = self.call("health")
        return None if reply.get("ok") else str(reply.get("error") or "unwell")

    def subscribe_state(self, callback: Callable[[dict[str, Any]], None]) -> zenoh.Subscriber[None]:
        """Receive the node's periodic state messages (``{"seq", "stamp_s", "state"}``)."""
        return self.session.declare_subscriber(
            f"{self.prefix}/state", lambda s: callback(json.loads(s.payload.to_bytes()))
        )

    def disconnect(self) -> None:
        """Stop watching the device."""
        with contextlib.suppress(Exception):
            self._presence.undeclare()


class ArmClient(DeviceClient):
    """The Arm interface over zenoh."""

    def joint_state(self) -> JointState:
        return joint_state_from(self.call("joint_state"))

    def tcp_pose(self) -> np.ndarray:
        return np.asarray(self.call("tcp_pose"), dtype=float)

    def move_joints(self, q_rad: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        return move_result_from(
            self.call("move_joints", {"q_rad": q_rad, "speed_scale": speed_scale}, motion=True)
        )

    def move_to_pose(self, T_world_tcp: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        return move_result_from(
            self.call("move_to_pose", {"T_world_tcp": T_world_tcp, "speed_scale": speed_scale}, motion=True)
        )

    def move_linear(self, T_world_tcp: np.ndarray, speed_m_s: float | None = None) -> MoveResult:
        return move_result_from(
            self.call("move_linear", {"T_world_tcp": T_world_tcp, "speed_m_s": speed_m_s}, motion=True)
        )

    def guarded_move_linear(
        self, T_world_tcp: np.ndarray, force_threshold_n: float, speed_m_s: float | None = None
    ) -> MoveResult:
        args = {"T_world_tcp": T_world_tcp, "force_threshold_n": force_threshold_n, "speed_m_s": speed_m_s}
        return move_result_from(self.call("guarded_move_linear", args, motion=True))

    def force_move_linear(
        self,
        T_world_tcp: np.ndarray,
        normal_world: np.ndarray,
        force_n: float,
        speed_m_s: float | None = None,
        stop_force_n: float | None = None,
    ) -> MoveResult:
        args = {
            "T_world_tcp": T_world_tcp,
            "normal_world": normal_world,
            "force_n": force_n,
            "speed_m_s": speed_m_s,
            "stop_force_n": stop_force_n,
        }
        return move_result_from(self.call("force_move_linear", args, motion=True))

    def stop(self) -> None:
        self.call("stop")

    def wrench(self) -> Wrench:
        return wrench_from(self.call("wrench"))


class GripperClient(DeviceClient):
    """The Gripper interface over zenoh."""

    def open(self, opening_m: float, wait: bool = True) -> GripperState:
        return gripper_state_from(self.call("open", {"opening_m": opening_m, "wait": wait}, motion=True))

    def close(self, effort: float = 1.0, wait: bool = True) -> GripperState:
        return gripper_state_from(self.call("close", {"effort": effort, "wait": wait}, motion=True))

    def state(self) -> GripperState:
        return gripper_state_from(self.call("state"))

    def stop(self) -> None:
        self.call("stop")


class ForceTorqueClient(DeviceClient):
    """The ForceTorqueSensor interface over zenoh."""

    def wrench(self) -> Wrench:
        return wrench_from(self.call("wrench"))

    def zero(self) -> None:
        self.call("zero")


def decode_frame(jpeg: bytes, meta: bytes | None) -> Frame:
    """A Frame from a JPEG payload and its JSON metadata attachment."""
    img = cv2.imdecode(np.frombuffer(jpeg, np.uint8), cv2.IMREAD_COLOR)
    if img is None:
        raise DeviceError("camera frame is not a decodable JPEG")
    m = json.loads(meta or b"{}")
    intr = (
        intrinsics_from(m["intrinsics"])
        if "intrinsics" in m
        else CameraIntrinsics(img.shape[1], img.shape[0], 1, 1, 0, 0)
    )
    return Frame(
        image_bgr=img, stamp_s=float(m.get("stamp_s", 0.0)), seq=int(m.get("seq", 0)), intrinsics=intr
    )


class CameraClient(DeviceClient):
    """The Camera interface over zenoh: ``read`` asks the node for a fresh frame; ``subscribe``
    receives the node's frame stream."""

    def intrinsics(self) -> CameraIntrinsics:
        return intrinsics_from(self.call("intrinsics"))

    def read(self) -> Frame:
        return decode_frame(*self.binary_call("read"))

    def subscribe(self, callback: Callable[[Frame], None]) -> zenoh.Subscriber[None]:
        """Decode every streamed frame and hand it to ``callback`` (on a zenoh thread: be quick)."""

        def on_sample(s: zenoh.Sample) -> None:
            callback(decode_frame(s.payload.to_bytes(), s.attachment.to_bytes() if s.attachment else None))

        return self.session.declare_subscriber(f"{self.prefix}/frame", on_sample)


class ScoopHandClient(DeviceClient):
    """The ScoopHand interface (the Soft ScoopGripper's four motors) over zenoh."""

    def set_dovetails(self, theta_r_rad: float, theta_l_rad: float, wait: bool = True) -> ScoopHandState:
        args = {"theta_r_rad": theta_r_rad, "theta_l_rad": theta_l_rad, "wait": wait}
        return scoop_hand_state_from(self.call("set_dovetails", args, motion=True))

    def flex_fingers(self, effort: float = 1.0, wait: bool = True) -> ScoopHandState:
        return scoop_hand_state_from(self.call("flex_fingers", {"effort": effort, "wait": wait}, motion=True))

    def extend_fingers(self, wait: bool = True) -> ScoopHandState:
        return scoop_hand_state_from(self.call("extend_fingers", {"wait": wait}, motion=True))

    def close_scoop(self, effort: float = 1.0, wait: bool = True) -> ScoopHandState:
        return scoop_hand_state_from(self.call("close_scoop", {"effort": effort, "wait": wait}, motion=True))

    def open_scoop(self, wait: bool = True) -> ScoopHandState:
        return scoop_hand_state_from(self.call("open_scoop", {"wait": wait}, motion=True))

    def state(self) -> ScoopHandState:
        return scoop_hand_state_from(self.call("state"))

    def stop(self) -> None:
        self.call("stop")


def decode_rgbd(body: bytes, meta: bytes | None) -> RgbdFrame:
    """An RgbdFrame from a node's .npz payload and its JSON metadata."""
    try:
        with np.load(io.BytesIO(body), allow_pickle=False) as z:
            image, depth_mm = z["image_bgr"], z["depth_mm"]
        m = json.loads(meta or b"{}")
        return RgbdFrame(
            image_bgr=image,
            depth_m=depth_mm.astype(np.float32) / 1000.0,
            T_world_camera=np.asarray(m["T_world_camera"], dtype=float),
            intrinsics=intrinsics_from(m["intrinsics"]),
            stamp_s=float(m.get("stamp_s", 0.0)),
            seq=int(m.get("seq", 0)),
        )
    except (OSError, ValueError, KeyError, json.JSONDecodeError) as e:
        raise DeviceError(f"RGB-D frame could not be decoded: {e}") from e


class DepthCameraClient(DeviceClient):
    """The DepthCamera interface over zenoh (lossless colour and depth in mm)."""

    def intrinsics(self) -> CameraIntrinsics:
        return intrinsics_from(self.call("intrinsics"))

    def read_rgbd(self) -> RgbdFrame:
        return decode_rgbd(*self.binary_call("read_rgbd"))
