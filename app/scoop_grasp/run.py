"""``scoopcell grasp``: one scoop grasp on the SSG bench, from a bench file.

In simulation the bench is built in this process, an object of Table 3.3 is put on the table
(free, or against the wall), the devices are served as zenoh nodes and the
``behaviors.scoop_grasp.executor`` machine drives them only through zenoh clients; the physics judges
whether the object reached the drop-off in the hand. With ``--connect`` it drives a bench
served elsewhere (``scoopcell sim BENCH.yaml`` or real drivers), and the outcome is what the
machine saw. Every state's outcome goes to ``runs/<run_id>/events.jsonl`` as it happens.
"""

from __future__ import annotations

import contextlib
import math
import time
from collections.abc import Callable
from dataclasses import asdict
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np
import zenoh
from scipy.spatial.transform import Rotation

from scoopcell.app.runs.recording import RecordingCamera
from scoopcell.app.runs.recording_sources import DeviceStreamRecorder, open_run_recording, record_sim_world
from scoopcell.app.runs.run_log import RunLog
from scoopcell.app.scoop_grasp.bench_file import SsgCellFile, load_ssg_cell
from scoopcell.app.scoop_grasp.sim_service import connect_ssg_bench, serve_ssg_bench
from scoopcell.behaviors.scoop_grasp.executor import PlaneName, ScoopGraspReport, ScoopGraspSettings
from scoopcell.behaviors.scoop_grasp.order import run_single_grasp
from scoopcell.devices.zenoh_config import loopback_settings, make_zenoh_config
from scoopcell.planners.bench_spec import ArmBenchSpec
from scoopcell.planners.objects import GraspObject

if TYPE_CHECKING:  # the simulation is imported only when a grasp runs in it
    from scoopcell.sim_cell.scoop_grasp.bench import SsgSimCell
    from scoopcell.sim_cell.scoop_grasp.world import PlacedObject


def dropoff_pose(cell: ArmBenchSpec, height_m: float = 0.12) -> np.ndarray:
    """T_world_tcp ``height_m`` above the drop-off box's floor (its walls are 5 cm), the scoop
    level and facing away from the base."""
    p = cell.container(cell.dropoff).pose.xyz_m
    b = cell.arm.base_pose.xyz_m
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("z", math.atan2(p[1] - b[1], p[0] - b[0])).as_matrix()
    T[:3, 3] = (p[0], p[1], p[2] + height_m)
    return T


def bench_grasp_settings(cell: SsgCellFile, **overrides: Any) -> ScoopGraspSettings:
    """The scoop grasp's settings for this bench: the slide oriented away from its arm's base,
    the carry to its drop-off; ``overrides`` set any other field."""
    base = cell.arm.base_pose.xyz_m
    return ScoopGraspSettings(arm_base_xy_m=(base[0], base[1]), dropoff_pose=dropoff_pose(cell), **overrides)


def grasp_in_sim(
    sim: SsgSimCell,
    cell: SsgCellFile,
    settings: ScoopGraspSettings,
    object_name: str,
    on_event: Callable[[str, dict[str, Any]], None] | None = None,
    held: Callable[[], bool] | None = None,
    camera: Any = None,
) -> ScoopGraspReport:
    """One scoop grasp on a simulated bench, on its own arm, hand and camera (``camera``
    instead, e.g. a recording wrapper), timed by the simulated clock, from the bench's home."""
    return run_single_grasp(
        sim.arm,
        sim.hand,
        camera if camera is not None else sim.camera,
        cell.gripper.geometry(),
        settings,
        tuple(cell.arm.home_q_rad),
        on_event=on_event,
        held=held,
        clock=lambda: sim.world.time_s,
        object_name=object_name,
    )


def against_wall_xy(
    cell: ArmBenchSpec, obj: GraspObject, xy_m: tuple[float, float], yaw_rad: float
) -> tuple[float, float]:
    """Where ``obj`` turned by ``yaw_rad`` touches the wall's face (1 mm gap), at ``xy_m``'s y."""
    hull = obj.mesh.convex_hull
    verts = (hull.vertices - obj.com_m)[:, :2] @ Rotation.from_euler("z", yaw_rad).as_matrix()[:2, :2].T
    return (cell.wall_face_x_m() - float(np.max(verts[:, 0])) - 0.001, xy_m[1])


def run_grasp(
    cell_path: Path,
    obj: GraspObject,
    plane: PlaneName = "table",
    against_wall: bool = False,
    yaw_rad: float = 0.0,
    seed: int = 0,
    runs_dir: Path = Path("runs"),
    connect: list[str] | None = None,
    objects_file: Path | None = None,
    record: bool = False,
) -> dict[str, Any]:
    """Run one grasp of ``obj`` (from ``objects_file``, recorded in the run folder); returns its
    summary (also written to the run folder). Events carry the bench's time since the grasp
    began (``sim_time_s``: simulated, or the wall clock against a bench served elsewhere);
    ``record``: a rerun recording in the run folder."""
    from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell

    cell = load_ssg_cell(cell_path)
    sim = None if connect else build_ssg_sim_cell(cell, seed=seed)
    object_name = obj.name
    placed = (
        place_on_bench(sim, cell, obj, cell.object_area_xy_m, yaw_rad, against_wall)
        if sim is not None
        else None
    )
    z = loopback_settings().with_endpoints(connect=connect)
    with contextlib.ExitStack() as stack:  # unwound in reverse: clients, log, nodes, session, world
        if sim is not None:
            stack.callback(sim.close)
        session = stack.enter_context(zenoh.open(make_zenoh_config(z)))
        if sim is not None:
            stack.callback(serve_ssg_bench(session, cell.cell_id, sim, cell.zenoh.state_period_s).close)
        log = stack.enter_context(RunLog(runs_dir))
        log.write_config(
            {
                "cell": str(cell_path.resolve()),
                "object": object_name,
                "objects_file": str(objects_file) if objects_file else None,
                "mass_kg": obj.mass_kg,
                "size_mm": list(obj.size_mm),
                **{"plane": plane, "against_wall": against_wall, "yaw_rad": yaw_rad},
                **{"seed": seed, "connect": connect},
            }
        )
        clients = connect_ssg_bench(session, cell.cell_id, call_timeout_s=cell.zenoh.call_timeout_s)
        stack.callback(clients.disconnect)
        clock: Callable[[], float] = (lambda: sim.world.time_s) if sim is not None else time.monotonic
        camera = (
            _recorded_camera(stack, log, sim, session, cell.cell_id, clients.camera, clock)
            if record
            else clients.camera
        )
        t0 = clock()

        def on_event(name: str, data: dict[str, Any]) -> None:
            log.event(name, sim_time_s=round(clock() - t0, 3), **data)

        held = None
        if sim is not None and placed is not None:
            floor_z = cell.container(cell.dropoff).pose.xyz_m[2]

            def held() -> bool:
                assert sim is not None and placed is not None
                return sim.world.held_in_hand(placed, sim.arm.tcp_pose()[:3, 3], floor_z)

        report = run_single_grasp(
            clients.arm,
            clients.hand,
            camera,
            cell.gripper.geometry(),
            bench_grasp_settings(cell, plane=plane, seed=seed),
            tuple(cell.arm.home_q_rad),
            on_event=on_event,
            held=held,
            object_name=object_name,
        )
        summary = _grasp_summary(log.run_id, object_name, report)
        log.write_summary(summary)
        return summary


def _grasp_summary(run_id: str, object_name: str, report: Any) -> dict[str, Any]:
    """A grasp's ``summary.json``: how it ended, where it failed, the plan, the states."""
    return {
        "run_id": run_id,
        "object": object_name,
        "outcome": report.outcome,
        "success": report.outcome == "done" and report.held_at_dropoff is not False,
        "held_at_dropoff": report.held_at_dropoff,
        "failed_in": report.failed_in,
        "reason": report.reason,
        "plane": report.plane,
        "plan": asdict(report.plan) if report.plan else None,
        "trace": report.trace,
        "duration_s": round(report.duration_s, 2),
    }


def _recorded_camera(
    stack: contextlib.ExitStack,
    log: RunLog,
    sim: SsgSimCell | None,
    session: zenoh.Session,
    cell_id: str,
    camera: Any,
    clock: Callable[[], float],
) -> RecordingCamera:
    """Record the grasp in its run folder: the simulated world (or the bench's device streams)
    and the frames the controller reads through the returned camera."""
    recording = open_run_recording(stack, log)
    if sim is not None:
        record_sim_world(recording, sim.world, sim.arm.tcp_pose)
    else:
        stack.callback(DeviceStreamRecorder(session, cell_id, recording, clock).close)
    return RecordingCamera(camera, recording)


def place_on_bench(
    sim: SsgSimCell,
    cell: SsgCellFile,
    obj: GraspObject,
    xy_m: tuple[float, float],
    yaw_rad: float,
    against_wall: bool,
    lateral_friction: float = 0.5,
) -> PlacedObject:
    """Put ``obj`` on the bench's table at ``xy_m`` (world, m) turned by ``yaw_rad`` — moved
    along x until it touches the wall if ``against_wall`` — and let it settle for 0.5 s."""
    if against_wall:
        xy_m = against_wall_xy(cell, obj, xy_m, yaw_rad)
    placed = sim.world.place_object(obj, xy_m, yaw_rad, lateral_friction=lateral_friction)
    sim.world.advance(0.5)
    return placed
