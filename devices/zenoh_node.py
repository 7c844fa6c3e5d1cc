"""A zenoh node that serves one device backend: RPC queryables, a state publication and a
presence (liveliness) token, all under ``scoopcell/<cell_id>/dev/<name>/``.

Keys: ``rpc/<verb>`` (JSON in, JSON out; a camera ``read`` replies with a JPEG payload and its
metadata as attachment), ``state`` (JSON, with ``stamp_s`` and ``seq``, at ``state_period_s``),
``frame`` (JPEG stream at ``frame_period_s``, cameras only), ``alive`` (liveliness token),
``health`` (JSON ``{"seq", "ok", "error"}`` at ``health_period_s``: the backend's own ``health()``
when it has one — a camera without fresh frames, a motor reporting a hardware error — so a
controller can fault on a device that is present but unwell).

Zenoh runs callbacks on its own threads, so the node never blocks in them: each query is
validated there; quick reads and ``stop`` are answered at once, long motions run one at a time
on a motion worker (so ``stop`` is served while a motion is in flight) and slow reads (a camera
render) on a small pool.
Nothing a client sends can crash the node: a bad request gets an error reply and moves nothing.
"""

from __future__ import annotations

import contextlib
import io
import json
import logging
import threading
from collections.abc import Callable
from concurrent.futures import ThreadPoolExecutor
from dataclasses import dataclass
from typing import Any

import cv2
import numpy as np
import zenoh
from pydantic import ValidationError

from scoopcell.devices.codec import dumps, to_jsonable
from scoopcell.devices.errors import DeviceError
from scoopcell.devices.interfaces import Frame, RgbdFrame
from scoopcell.devices.rpc_schema import STATE_VERB, VERBS, DeviceKind, NoArgs

log = logging.getLogger(__name__)
ARRAY_ARGS = {"q_rad", "T_world_tcp"}
MAX_REQUEST_BYTES = 64 * 1024
_JSON = zenoh.Encoding.APPLICATION_JSON  # looked up once: each attribute access builds a new one
_EMPTY_REQUESTS = frozenset({b"", b"{}", b'{"args":{}}', b'{"args": {}}'})  # no JSON to parse


def device_prefix(cell_id: str, name: str) -> str:
    """The key prefix of a device: ``scoopcell/<cell_id>/dev/<name>``."""
    return f"scoopcell/{cell_id}/dev/{name}"


def error_reply(kind: str, message: str) -> bytes:
    """The JSON bytes of an error reply."""
    return json.dumps({"ok": False, "error": {"kind": kind, "message": message}}).encode()


def encode_rgbd(frame: RgbdFrame) -> tuple[bytes, bytes]:
    """An RGB-D frame as lossless bytes (an .npz of the BGR image and the depth in mm as
    uint16) and its JSON metadata (pose, intrinsics, stamp, seq)."""
    buf = io.BytesIO()
    depth_mm = np.clip(np.round(frame.depth_m * 1000.0), 0, 65535).astype(np.uint16)
    np.savez_compressed(buf, image_bgr=frame.image_bgr, depth_mm=depth_mm)
    meta = {
        "T_world_camera": frame.T_world_camera.tolist(),
        "intrinsics": to_jsonable(frame.intrinsics),
        "stamp_s": frame.stamp_s,
        "seq": frame.seq,
    }
    return buf.getvalue(), json.dumps(meta).encode()


def encode_frame(frame: Frame, jpeg_quality: int = 90) -> tuple[bytes, bytes]:
    """JPEG bytes of a frame and its JSON metadata (stamp, seq, intrinsics)."""
    ok, buf = cv2.imencode(".jpg", frame.image_bgr, [cv2.IMWRITE_JPEG_QUALITY, jpeg_quality])
    if not ok:
        raise DeviceError("JPEG encoding failed")
    meta = {"stamp_s": frame.stamp_s, "seq": frame.seq, "intrinsics": to_jsonable(frame.intrinsics)}
    return buf.tobytes(), json.dumps(meta).encode()


@dataclass
class NodeStats:
    """Counters a test or an operator can read."""

    served: int = 0
    refused: int = 0


class DeviceNode:
    """Serves ``backend`` (an object satisfying the device interface of ``kind``) on zenoh."""

    def __init__(
        self,
        session: zenoh.Session,
        cell_id: str,
        name: str,
        kind: DeviceKind,
        backend: Any,
        state_period_s: float | None = 0.05,
        frame_period_s: float | None = None,
        health_period_s: float | None = 0.2,
    ) -> None:
        self.session, self.name, self.kind, self.backend = session, name, kind, backend
        self.prefix = device_prefix(cell_id, name)
        self.verbs = VERBS[kind]
        # Reads without arguments, answered on zenoh's thread by the short path.
        self._plain_reads = frozenset(
            v for v, verb in self.verbs.items() if verb.args is NoArgs and not verb.motion and not verb.slow
        )
        self._ping = {"name": name, "kind": kind}
        self.stats = NodeStats()
        self._motion_pool = ThreadPoolExecutor(1, thread_name_prefix=f"{name}-motion")
        self._quick_pool = ThreadPoolExecutor(2, thread_name_prefix=f"{name}-rpc")
        self._motion_busy = threading.Lock()
        self._closing = threading.Event()
        self._seq = 0
        self._state_pub = session.declare_publisher(
            f"{self.prefix}/state", encoding=zenoh.Encoding.APPLICATION_JSON
        )
        self._frame_pub = (
            session.declare_publisher(f"{self.prefix}/frame", encoding=zenoh.Encoding.IMAGE_JPEG)
            if kind == "camera"
            else None
        )
        self._health_pub = session.declare_publisher(
            f"{self.prefix}/health", encoding=zenoh.Encoding.APPLICATION_JSON
        )
        self._health_seq = 0
        self._queryable = session.declare_queryable(f"{self.prefix}/rpc/*", self._on_query)
        self._token = session.liveliness().declare_token(f"{self.prefix}/alive")
        self._threads = []
        if state_period_s and STATE_VERB[kind]:
            self._threads.append(
                threading.Thread(target=self._publish_state, args=(state_period_s,), daemon=True)
            )
        if frame_period_s and kind == "camera":
            self._threads.append(
                threading.Thread(target=self._publish_frames, args=(frame_period_s,), daemon=True)
            )
        if health_period_s:
            self._threads.append(
                threading.Thread(target=self._publish_health, args=(health_period_s,), daemon=True)
            )
        for t in self._threads:
            t.start()

    # -- queries (on zenoh's threads: validate and hand off, never block) --------------
    def _on_query(self, query: zenoh.Query) -> None:
        verb_name = str(query.key_expr).rpartition("/")[2]
        payload = query.payload
        raw = payload.to_bytes() if payload is not None else b""
        if verb_name in self._plain_reads and raw in _EMPTY_REQUESTS:
            self._answer_read(query, verb_name)  # nothing to check, nothing to hand off
            return
        verb = self.verbs.get(verb_name)
        if verb is None:
            self._refuse(
                query,
                "BadRequest",
                f"unknown method {verb_name!r} for a {self.kind} (known: {sorted(self.verbs)})",
            )
            return
        if len(raw) > MAX_REQUEST_BYTES:
            self._refuse(query, "BadRequest", f"request of {len(raw)} bytes exceeds {MAX_REQUEST_BYTES}")
            return
        try:
            body = {} if raw in _EMPTY_REQUESTS else json.loads(raw)
        except (json.JSONDecodeError, UnicodeDecodeError) as e:
            self._refuse(query, "BadRequest", f"request is not JSON: {e}")
            return
        if not isinstance(body, dict) or not isinstance(body.get("args", {}), dict) or set(body) - {"args"}:
            self._refuse(query, "BadRequest", 'request must be an object {"args": {...}}')
            return
        try:
            given = body.get("args", {})
            # A verb without arguments called without arguments needs no model round trip.
            args = {} if (verb.args is NoArgs and not given) else verb.args.model_validate(given).model_dump()
        except ValidationError as e:
            first = e.errors()[0]
            where = ".".join(str(p) for p in first["loc"]) or "args"
            self._refuse(query, "BadRequest", f"argument {where}: {first['msg']}")
            return
        if verb.motion:
            if not self._motion_busy.acquire(blocking=False):
                self._refuse(query, "DeviceBusy", f"{self.name} is executing a motion; stop it first")
                return
            self._motion_pool.submit(self._serve, query, verb_name, args, True)
        elif verb.slow:
            self._quick_pool.submit(self._serve, query, verb_name, args, False)
        elif verb_name in self._plain_reads:
            self._answer_read(query, verb_name)  # a read whose request was spelled otherwise
        else:
            self._serve(query, verb_name, args, False)  # a quick read or stop: answered at once

    def _refuse(self, query: zenoh.Query, kind: str, message: str) -> None:
        self.stats.refused += 1
        try:
            query.reply(query.key_expr, error_reply(kind, message), encoding=zenoh.Encoding.APPLICATION_JSON)
        finally:
            query.drop()

    def _answer_read(self, query: zenoh.Query, verb: str) -> None:
        """Answer a read without arguments at once (``ping``, joint state, pose, ...)."""
        try:
            result = self._ping if verb == "ping" else getattr(self.backend, verb)()
            body = dumps({"ok": True, "result": result})
            self.stats.served += 1
        except Exception as e:  # every failure becomes an error reply, the node lives on
            body = self._failure_reply(verb, e)
        try:
            query.reply(query.key_expr, body, encoding=_JSON)
        except Exception:  # the client may be gone
            log.debug("could not reply to %s", verb)
        finally:
            query.drop()

    def _failure_reply(self, verb: str, e: Exception) -> bytes:
        """The error reply for a call that raised (logged with its traceback when unexpected)."""
        kind = type(e).__name__ if isinstance(e, DeviceError | ValueError) else "DeviceError"
        if not isinstance(e, DeviceError | ValueError):
            log.exception("%s.%s failed", self.name, verb)
        return error_reply(kind, str(e))

    # -- workers -----------------------------------------------------------------------
    def _serve(self, query: zenoh.Query, verb: str, args: dict[str, Any], motion: bool) -> None:
        busy = motion
        try:
            call_args = {k: (np.asarray(v, dtype=float) if k in ARRAY_ARGS else v) for k, v in args.items()}
            if verb == "health":
                result: Any = {"ok": (problem := self.health()) is None, "error": problem}
            else:
                result = getattr(self.backend, verb)(**call_args)
            if busy:
                # Free the motion slot before the reply: a client that sends its next motion
                # the moment this one is answered must not find the device still busy.
                self._motion_busy.release()
                busy = False
            if isinstance(result, Frame):
                jpeg, meta = encode_frame(result)
                query.reply(query.key_expr, jpeg, encoding=zenoh.Encoding.IMAGE_JPEG, attachment=meta)
            elif isinstance(result, RgbdFrame):
                body, meta = encode_rgbd(result)
                query.reply(
                    query.key_expr, body, encoding=zenoh.Encoding.APPLICATION_OCTET_STREAM, attachment=meta
                )
            else:
                query.reply(query.key_expr, dumps({"ok": True, "result": result}), encoding=_JSON)
            self.stats.served += 1
        except Exception as e:  # every failure becomes an error reply, the node lives on
            if busy:
                self._motion_busy.release()
                busy = False
            try:
                query.reply(query.key_expr, self._failure_reply(verb, e), encoding=_JSON)
            except Exception:  # the client may be gone
                log.debug("could not reply to %s", verb)
        finally:
            query.drop()
            if busy:
                self._motion_busy.release()

    def _publish_state(self, period_s: float) -> None:
        verb = STATE_VERB[self.kind]
        assert verb is not None
        while not self._closing.wait(period_s):
            try:
                if not self._state_pub.matching_status.matching:  # type: ignore[attr-defined]  # zenoh's stub says bool
                    continue  # nobody listens: do not read the device for nothing
                state = getattr(self.backend, verb)()
                self._seq += 1
                msg = {
                    "seq": self._seq,
                    "stamp_s": float(getattr(state, "stamp_s", 0.0)),
                    "state": to_jsonable(state),
                }
                self._state_pub.put(json.dumps(msg).encode())
            except Exception:  # a publishing hiccup must not kill the node
                log.exception("%s: state publication failed", self.name)

    def health(self) -> str | None:
        """What is wrong with the device (None when it is well): the backend's ``health()``,
        or the reason that call itself failed."""
        check = getattr(self.backend, "health", None)
        if check is None:
            return None
        try:
            problem: str | None = check()
            return problem
        except Exception as e:  # a device that cannot even say how it is, is not well
            return f"health check failed: {type(e).__name__}: {e}"

    def _publish_health(self, period_s: float) -> None:
        while not self._closing.wait(period_s):
            try:
                if not self._health_pub.matching_status.matching:  # type: ignore[attr-defined]  # zenoh's stub says bool
                    continue
                problem = self.health()
                self._health_seq += 1
                msg = {"seq": self._health_seq, "ok": problem is None, "error": problem}
                self._health_pub.put(json.dumps(msg).encode())
            except Exception:
                log.exception("%s: health publication failed", self.name)

    def _publish_frames(self, period_s: float) -> None:
        assert self._frame_pub is not None
        while not self._closing.wait(period_s):
            try:
                if not self._frame_pub.matching_status.matching:  # type: ignore[attr-defined]  # zenoh's stub says bool
                    continue
                jpeg, meta = encode_frame(self.backend.read())
                self._frame_pub.put(jpeg, attachment=meta)
            except Exception:
                log.exception("%s: frame publication failed", self.name)

    def close(self) -> None:
        """Withdraw the presence token first (clients see the device go), then everything else."""
        self._closing.set()
        undeclares: tuple[Callable[[], object], ...] = (self._token.undeclare, self._queryable.undeclare)
        for undeclare in undeclares:
            with contextlib.suppress(Exception):  # the session may already be closed
                undeclare()
        for t in self._threads:  # the publishers' threads use their publishers until they stop
            t.join(timeout=2.0)
        for pub in (self._state_pub, self._health_pub):
            with contextlib.suppress(Exception):
                pub.undeclare()
        if self._frame_pub is not None:
            with contextlib.suppress(Exception):
                self._frame_pub.undeclare()
        self._motion_pool.shutdown(wait=False, cancel_futures=True)
        self._quick_pool.shutdown(wait=False, cancel_futures=True)

    def __enter__(self) -> DeviceNode:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()
