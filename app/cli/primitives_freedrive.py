"""``scoopcell demos record --freedrive``: one demonstration on the real bench, the operator
guiding the UR5 by hand (``app.primitives.freedrive``): the bench file's drivers (``devices:``
— the arm over RTDE, the SSG's Dynamixel hand, the RealSense camera), the object perceived
once before the arm is freed, the episode added to the dataset at ``--out`` (sessions one after
another build one dataset; one at another frame rate is refused before anything moves), the
keys obeyed beside it (``input_episode_NNNNNN.jsonl``; a session that wrote no episode
``input_<date-time>_no_episode.jsonl``)."""

from __future__ import annotations

import contextlib
import json
import time
from pathlib import Path
from typing import Any

from scoopcell.app.config.primitives_grasp import grasp_settings
from scoopcell.app.primitives.dataset import read_dataset, write_dataset
from scoopcell.app.primitives.freedrive import FREEDRIVE_KEYS, FreedriveSession, FreedriveSettings
from scoopcell.app.primitives.teleop import FileKeys, KeySource, TerminalKeys
from scoopcell.app.scoop_grasp.bench_file import SsgCellFile
from scoopcell.app.services.device_process import NoSuchBackend, make_backend
from scoopcell.behaviors.primitives.executor import perceive_object
from scoopcell.planners.primitives.object_model import object_frame


def ur_arm(cell: SsgCellFile) -> Any:
    """The bench's UR5 as an RTDE backend with freedrive (not wrapped in the cell's motion
    limits: in teach mode the operator moves it). NoSuchBackend when the bench file names no
    ``ur_rtde`` arm."""
    from scoopcell.devices.ur.rtde_arm import URConfig, URRtdeArm
    from scoopcell.planners.trajectory import MotionLimits
    from scoopcell.sim_cell.scoop_grasp.bench import ssg_kinematics

    cfg = cell.devices.arm
    if cfg is None or cfg.backend != "ur_rtde":
        raise NoSuchBackend(
            "freedrive needs the bench file's devices.arm to be a UR over RTDE (backend: ur_rtde),"
            " e.g. config/cells/ssg_ur5_primitives_real.yaml"
        )
    return URRtdeArm(
        URConfig(**cfg.model_dump(exclude={"backend"})),
        ssg_kinematics(cell),
        MotionLimits.from_safety(cell.safety),
        cell.gripper.T_flange_tcp(),
    )


def dataset_fps(out: Path) -> int | None:
    """The frame rate of the dataset already at ``out`` (None where there is none)."""
    info = out / "meta" / "info.json"
    return int(json.loads(info.read_text(encoding="utf-8"))["fps"]) if info.is_file() else None


def record_freedrive(
    cell: SsgCellFile,
    object_name: str,
    shape_class: str | None,
    out: Path,
    keys_path: Path | None,
    settings: FreedriveSettings,
    arm: Any | None = None,
    hand: Any | None = None,
    camera: Any | None = None,
) -> dict[str, Any]:
    """Connect the bench's devices (or use those given), perceive the object, record one
    freedrive demonstration and write it; the episode's summary. ``FreedriveAborted`` (frames
    saved in ``out``) when the session breaks off; ValueError, before any device is touched,
    when ``out`` holds a dataset recorded at another rate."""
    fps = dataset_fps(out)
    if fps is not None and fps != settings.rate_hz:
        raise ValueError(
            f"{out} holds demonstrations at {fps} Hz: record at --rate-hz {fps}, or to another --out"
        )
    arm = arm if arm is not None else ur_arm(cell)
    hand = hand if hand is not None else make_backend(cell, "hand", {})[1]
    camera = camera if camera is not None else make_backend(cell, "camera", {})[1]
    keys: KeySource = FileKeys(keys_path, FREEDRIVE_KEYS) if keys_path is not None else TerminalKeys()
    with contextlib.ExitStack() as stack:
        for device in (arm, hand, camera):  # a limits wrapper passes connect on to its driver
            device.connect()
            stack.callback(device.disconnect)
        s = grasp_settings(cell, 0)
        points = perceive_object(camera.read_rgbd(), s)
        session = FreedriveSession(
            arm,
            hand,
            keys,
            object_name,
            shape_class,
            object_frame(points, s.arm_base_xy_m),
            points,
            settings,
        )
        earlier = read_dataset(out) if fps is not None else []
        episode = None
        try:
            episode = session.run(out)
        finally:
            out.mkdir(parents=True, exist_ok=True)
            name = (
                f"input_episode_{len(earlier):06d}.jsonl"
                if episode is not None
                else f"input_{time.strftime('%Y%m%d-%H%M%S')}_no_episode.jsonl"
            )
            (out / name).write_text("".join(json.dumps(r) + "\n" for r in session.log), encoding="utf-8")
    if episode is not None:
        write_dataset(out, [*earlier, episode], settings.rate_hz, {"synthetic": False})
    return {
        "dataset": str(out),
        "episodes": len(earlier) + (episode is not None),
        "held": bool(episode is not None and episode.held),
        "keys": len(session.log),
        "pregrasp": None if episode is None else [round(float(v), 4) for v in episode.pregrasp],
        "frames": None if episode is None else len(episode.timestamps_s),
    }
