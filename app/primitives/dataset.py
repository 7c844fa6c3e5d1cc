"""The demonstrations dataset of the primitives system, on disk in the LeRobot dataset layout
(v2.1: parquet episodes plus JSON metadata, so that ecosystem's tools can read the frames):

    <root>/meta/info.json          codebase_version, fps, features, counts, data_path, and ours:
                                   the sources, attempts made and kept
    <root>/meta/episodes.jsonl     one line per episode: episode_index, tasks, length, and ours:
                                   object, shape_class, source, user, strategy, held,
                                   pregrasp_frame, reach_start_frame, T_world_object, lwh_m,
                                   pregrasp (p in {O})
    <root>/meta/tasks.jsonl        task_index, task ("grasp the <object>")
    <root>/data/chunk-000/episode_000000.parquet
                                   one row per frame: timestamp, frame_index, episode_index,
                                   index, task_index, observation.state (11 floats: the TCP in
                                   the world — x, y, z (m), qx, qy, qz, qw —, the dovetails
                                   (rad, right, left), the mean finger flexion and the scoop
                                   angle (rad)), action (the next frame's state; the last repeats)
    <root>/clouds/episode_000000.npy
                                   the object's partial point cloud from the cell's depth camera
                                   (world frame, m, float32) — not a LeRobot feature

Every episode given is written, with its outcome (``held``); the synthetic campaign gives only
the held ones (``info.json`` counts its attempts), fitting reads only the held ones."""

from __future__ import annotations

import hashlib
import json
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq

CODEBASE_VERSION = "v2.1"
STATE_NAMES = [
    "x_m",
    "y_m",
    "z_m",
    "qx",
    "qy",
    "qz",
    "qw",
    "dovetail_r_rad",
    "dovetail_l_rad",
    "flex_rad",
    "scoop_rad",
]
CHUNK = "chunk-000"


@dataclass
class Episode:
    """One demonstration: its object, source (``synthetic``, ``teleop``, ``freedrive``), user,
    the strategy a synthetic user meant (None for a person), whether the grasp held, the frames
    (time (s) and state (n, 11), ``STATE_NAMES``), the frame where the fingers closed (for an
    object taller than the fingers, which are curled before the reach, where the chosen path
    ended), the object's pose and box (m) and cloud (world, m), the pre-grasp p in {O}, and
    the frame where the reach began (before it the arm brought the hand to the reach's
    start)."""

    object: str
    shape_class: str | None
    source: str
    user: str
    strategy: str | None
    held: bool
    timestamps_s: np.ndarray
    state: np.ndarray
    pregrasp_frame: int
    T_world_object: np.ndarray
    lwh_m: np.ndarray
    pregrasp: np.ndarray
    cloud_world_m: np.ndarray = field(default_factory=lambda: np.zeros((0, 3), dtype=np.float32))
    reach_start_frame: int = 0

    def meta(self, index: int) -> dict[str, Any]:
        """The episode's line of ``episodes.jsonl``."""
        return {
            "episode_index": index,
            "tasks": [f"grasp the {self.object}"],
            "length": len(self.timestamps_s),
            "object": self.object,
            "shape_class": self.shape_class,
            "source": self.source,
            "user": self.user,
            "strategy": self.strategy,
            "held": self.held,
            "pregrasp_frame": self.pregrasp_frame,
            "reach_start_frame": self.reach_start_frame,
            "T_world_object": np.round(self.T_world_object, 6).tolist(),
            "lwh_m": np.round(self.lwh_m, 6).tolist(),
            "pregrasp": np.round(self.pregrasp, 6).tolist(),
        }

    def tcp_poses(self) -> np.ndarray:
        """The TCP poses (n, 4, 4) in the world."""
        from scipy.spatial.transform import Rotation

        T = np.tile(np.eye(4), (len(self.state), 1, 1))
        T[:, :3, :3] = Rotation.from_quat(self.state[:, 3:7]).as_matrix()
        T[:, :3, 3] = self.state[:, :3]
        return T


def _features(fps: int) -> dict[str, Any]:
    return {
        "observation.state": {"dtype": "float32", "shape": [len(STATE_NAMES)], "names": STATE_NAMES},
        "action": {"dtype": "float32", "shape": [len(STATE_NAMES)], "names": STATE_NAMES},
        "timestamp": {"dtype": "float32", "shape": [1], "names": None},
        "frame_index": {"dtype": "int64", "shape": [1], "names": None},
        "episode_index": {"dtype": "int64", "shape": [1], "names": None},
        "index": {"dtype": "int64", "shape": [1], "names": None},
        "task_index": {"dtype": "int64", "shape": [1], "names": None},
    }


def episode_table(ep: Episode, episode_index: int, first_index: int, task_index: int) -> pa.Table:
    """The episode's frames as a parquet table (the LeRobot columns)."""
    state = np.asarray(ep.state, dtype=np.float32)
    action = np.vstack([state[1:], state[-1:]])
    n = len(state)
    return pa.table(
        {
            "observation.state": pa.array(state.tolist(), type=pa.list_(pa.float32())),
            "action": pa.array(action.tolist(), type=pa.list_(pa.float32())),
            "timestamp": pa.array(np.asarray(ep.timestamps_s, dtype=np.float32)),
            "frame_index": pa.array(np.arange(n, dtype=np.int64)),
            "episode_index": pa.array(np.full(n, episode_index, dtype=np.int64)),
            "index": pa.array(np.arange(first_index, first_index + n, dtype=np.int64)),
            "task_index": pa.array(np.full(n, task_index, dtype=np.int64)),
        }
    )


def write_dataset(
    root: Path, episodes: list[Episode], fps: int, extra_info: dict[str, Any] | None = None
) -> Path:
    """Write ``episodes`` as a dataset at ``root`` (replacing one there)."""
    kept = list(episodes)
    (root / "meta").mkdir(parents=True, exist_ok=True)
    (root / "data" / CHUNK).mkdir(parents=True, exist_ok=True)
    (root / "clouds").mkdir(exist_ok=True)
    for old in (*(root / "data" / CHUNK).glob("*.parquet"), *(root / "clouds").glob("*.npy")):
        old.unlink()
    tasks = sorted({f"grasp the {e.object}" for e in kept})
    task_index = {t: i for i, t in enumerate(tasks)}
    frames = 0
    with open(root / "meta" / "episodes.jsonl", "w", encoding="utf-8") as f:
        for i, ep in enumerate(kept):
            table = episode_table(ep, i, frames, task_index[f"grasp the {ep.object}"])
            pq.write_table(table, root / "data" / CHUNK / f"episode_{i:06d}.parquet")
            np.save(root / "clouds" / f"episode_{i:06d}.npy", np.asarray(ep.cloud_world_m, dtype=np.float32))
            f.write(json.dumps(ep.meta(i)) + "\n")
            frames += len(ep.timestamps_s)
    with open(root / "meta" / "tasks.jsonl", "w", encoding="utf-8") as f:
        for t, i in task_index.items():
            f.write(json.dumps({"task_index": i, "task": t}) + "\n")
    info = {
        "codebase_version": CODEBASE_VERSION,
        "robot_type": "ssg",
        "fps": fps,
        "total_episodes": len(kept),
        "total_frames": frames,
        "total_tasks": len(tasks),
        "total_chunks": 1,
        "chunks_size": 1000,
        "splits": {"train": f"0:{len(kept)}"},
        "data_path": "data/chunk-{episode_chunk:03d}/episode_{episode_index:06d}.parquet",
        "video_path": None,
        "features": _features(fps),
        "held": sum(e.held for e in kept),
        "sources": sorted({e.source for e in kept}),
        **(extra_info or {}),
    }
    (root / "meta" / "info.json").write_text(json.dumps(info, indent=2) + "\n", encoding="utf-8")
    return root


def read_dataset(root: Path) -> list[Episode]:
    """The episodes of the dataset at ``root``."""
    meta_path = root / "meta" / "episodes.jsonl"
    if not meta_path.is_file():
        raise FileNotFoundError(f"{root}: not a demonstrations dataset (no meta/episodes.jsonl)")
    out = []
    for line in meta_path.read_text(encoding="utf-8").splitlines():
        m = json.loads(line)
        i = int(m["episode_index"])
        table = pq.read_table(root / "data" / CHUNK / f"episode_{i:06d}.parquet")
        cloud_path = root / "clouds" / f"episode_{i:06d}.npy"
        out.append(
            Episode(
                object=m["object"],
                shape_class=m["shape_class"],
                source=m["source"],
                user=m["user"],
                strategy=m["strategy"],
                held=bool(m["held"]),
                timestamps_s=np.asarray(table.column("timestamp").to_numpy(), dtype=float),
                state=np.asarray(table.column("observation.state").to_pylist(), dtype=float),
                pregrasp_frame=int(m["pregrasp_frame"]),
                reach_start_frame=int(m.get("reach_start_frame", 0)),
                T_world_object=np.asarray(m["T_world_object"], dtype=float),
                lwh_m=np.asarray(m["lwh_m"], dtype=float),
                pregrasp=np.asarray(m["pregrasp"], dtype=float),
                cloud_world_m=np.load(cloud_path) if cloud_path.is_file() else np.zeros((0, 3), np.float32),
            )
        )
    return out


def dataset_hash(root: Path) -> str:
    """sha256 of the dataset's metadata and frame files (what a fitted model was fitted on)."""
    h = hashlib.sha256()
    files = [root / "meta" / "episodes.jsonl", *sorted((root / "data" / CHUNK).glob("*.parquet"))]
    for p in files:
        h.update(p.name.encode())
        h.update(p.read_bytes())
    return h.hexdigest()
