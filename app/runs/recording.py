"""Recording a run for rerun's viewer (``--record``): ``<run dir>/recording.rrd``.

What goes in, on one timeline ``sim_time`` (s; the simulated clock in simulation, the devices'
stamps on a real cell): the cell's state transitions and every event (``events`` text log, and
``cell/state``), the arm's joints (``arm/q/<joint>``, rad) and TCP (``world/tcp``), the
gripper's joints or state (``gripper/...``), the wrist force (``ft/force/{x,y,z}``, N), the
palm camera's frames as the controller reads them (``camera/image``), the items the scan
detected (``world/detected``, m, world frame) and, in simulation, where every item truly is
(``world/items``). rerun-sdk is an extra (``pip install 'scoopcell[viewer]'``, which ``make``
installs): without it ``--record`` is refused with that line.
"""

from __future__ import annotations

import json
import threading
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

RECORDING_FILE = "recording.rrd"
NOT_INSTALLED = "recording needs rerun-sdk: pip install 'scoopcell[viewer]' (make installs it)"


class RecordingUnavailable(RuntimeError):
    """rerun-sdk is not installed."""


def _rerun() -> Any:
    try:
        import rerun
    except ImportError:
        raise RecordingUnavailable(NOT_INSTALLED) from None
    return rerun


def require_rerun() -> None:
    """Raise RecordingUnavailable (with how to install it) unless rerun-sdk can be imported."""
    _rerun()


class RunRecording:
    """One run's recording, written to ``path`` as it goes (rerun's file sink). Thread-safe:
    the controller's thread, the physics step hook and zenoh's threads all log into it."""

    def __init__(self, path: Path, recording_id: str) -> None:
        self.rr = _rerun()
        self.path = path
        path.parent.mkdir(parents=True, exist_ok=True)
        # Chunks of a second or a MiB: many small series samples would otherwise each make a
        # chunk of their own (about 2 KiB of overhead per sample).
        batching = self.rr.ChunkBatcherConfig(flush_tick=1.0, flush_num_bytes=1 << 20, flush_num_rows=10_000)
        self.rec = self.rr.RecordingStream("scoopcell", recording_id=recording_id, batcher_config=batching)
        self.rec.save(str(path))
        self._lock = threading.Lock()
        self._t_s = 0.0
        self._series_named: set[str] = set()

    def _at(self, t_s: float | None) -> None:
        if t_s is not None:
            self._t_s = max(float(t_s), 0.0)
        self.rec.set_time("sim_time", duration=self._t_s)

    # -- events ----------------------------------------------------------------------------
    def event(self, event: dict[str, Any]) -> None:
        """One event of the run (as ``events.jsonl`` holds it) on the timeline at its
        ``sim_time_s`` (or after the last one): its line in the ``events`` log; a transition
        is also the cell's state; a scan's centres are the detected items."""
        rr = self.rr
        kind = str(event.get("kind", "event"))
        skip = {"seq", "wall_time", "kind", "sim_time_s"}
        text = kind + " " + " ".join(f"{k}={json.dumps(v)}" for k, v in event.items() if k not in skip)
        level = "ERROR" if kind in ("fault", "controller_error") else "INFO"
        with self._lock:
            self._at(event.get("sim_time_s"))
            self.rec.log("events", rr.TextLog(text, level=level))
            if kind == "transition" and "state" in event:
                self.rec.log("cell/state", rr.TextLog(str(event["state"])))
            centres = event.get("centres_m")
            if isinstance(centres, list) and centres:
                self.rec.log(
                    "world/detected", rr.Points3D(np.asarray(centres, float), radii=0.012, colors=[230, 40, 40])
                )

    def event_line(self, line: str) -> None:
        """A RunLog listener: each event's JSON line."""
        try:
            event = json.loads(line)
        except ValueError:
            return
        if isinstance(event, dict):
            self.event(event)

    def task_event(self, name: str, data: dict[str, Any], t_s: float | None) -> None:
        """An executor's event (``on_event(name, data)``) where no RunLog writes one (a trial)."""
        self.event({"kind": name, "sim_time_s": t_s, **data})

    # -- devices ---------------------------------------------------------------------------
    def _series(self, entity: str, names: list[str], values: list[float]) -> None:
        """One plot of several named series (names logged once, as static)."""
        if entity not in self._series_named:
            self.rec.log(entity, self.rr.SeriesLines(names=names), static=True)
            self._series_named.add(entity)
        self.rec.log(entity, self.rr.Scalars(values))

    def arm(self, t_s: float, q_rad: np.ndarray, T_world_tcp: np.ndarray | None, names: list[str] | None = None) -> None:
        """The arm's joint angles (rad; one plot ``arm/q``) and, when known, its TCP pose
        (world frame)."""
        rr = self.rr
        with self._lock:
            self._at(t_s)
            labels = names or [f"j{k}" for k in range(len(q_rad))]
            self._series("arm/q", labels, [float(q) for q in q_rad])
            if T_world_tcp is not None:
                self.rec.log(
                    "world/tcp",
                    rr.Transform3D(translation=T_world_tcp[:3, 3], mat3x3=T_world_tcp[:3, :3]),
                )

    def scalars(self, t_s: float, entity: str, values: dict[str, float]) -> None:
        """Named scalars as one plot ``entity`` (a gripper's joints in rad, a force in N)."""
        with self._lock:
            self._at(t_s)
            self._series(entity, list(values), [float(v) for v in values.values()])

    def points(self, t_s: float, entity: str, xyz_m: np.ndarray, labels: list[str]) -> None:
        """Labelled points in the world frame (m)."""
        with self._lock:
            self._at(t_s)
            self.rec.log(entity, self.rr.Points3D(xyz_m, labels=labels, radii=0.01))

    def strip(self, t_s: float, entity: str, xyz_m: np.ndarray) -> None:
        """A line through points in the world frame (m): the arm's links as a skeleton."""
        with self._lock:
            self._at(t_s)
            self.rec.log(entity, self.rr.LineStrips3D([xyz_m], radii=0.012, colors=[60, 60, 60]))

    def frame_jpeg(self, t_s: float | None, jpeg: bytes) -> None:
        """A camera frame, JPEG bytes as the camera sent them."""
        with self._lock:
            self._at(t_s)
            self.rec.log("camera/image", self.rr.EncodedImage(contents=jpeg, media_type="image/jpeg"))

    def close(self) -> None:
        """Flush and close the file."""
        with self._lock:
            self.rec.flush()
            self.rec.disconnect()


@dataclass
class RecordingCamera:
    """A camera (any :class:`~scoopcell.devices.interfaces.Camera`
    or :class:`DepthCamera`) whose frames the controller reads are also recorded, as JPEG at
    ``jpeg_quality`` (none while ``recording`` is None)."""

    camera: Any
    recording: RunRecording | None
    jpeg_quality: int = 80

    def intrinsics(self) -> Any:
        """The camera's intrinsics."""
        return self.camera.intrinsics()

    def read(self) -> Any:
        """The camera's frame (a :class:`Camera`), recorded on the way."""
        return self._recorded(self.camera.read())

    def read_rgbd(self) -> Any:
        """The camera's colour and depth frame (a :class:`DepthCamera`), its colour recorded."""
        return self._recorded(self.camera.read_rgbd())

    def _recorded(self, frame: Any) -> Any:
        import cv2

        if self.recording is None:  # between a service's orders
            return frame
        ok, buf = cv2.imencode(".jpg", frame.image_bgr, [cv2.IMWRITE_JPEG_QUALITY, self.jpeg_quality])
        if ok:
            self.recording.frame_jpeg(None, buf.tobytes())  # at the controller's time
        return frame

    def __getattr__(self, name: str) -> Any:  # health() and what else a backend offers
        return getattr(self.camera, name)


def recording_path(run_dir: Path) -> Path:
    """Where a run's next recording goes: ``recording.rrd``, or ``recording-<n>.rrd`` when a
    resumed run already has one (each piece of a run is kept)."""
    path = run_dir / RECORDING_FILE
    n = 2
    while path.exists():
        path = run_dir / f"recording-{n}.rrd"
        n += 1
    return path
