"""Runs the scripted pick-and-place task in the simulated cell and judges the outcome."""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np
import zenoh

from app.config import ResolvedTask
from app.run_log import RunLog
from app.sim_service import connect_cell, serve_sim_cell
from behaviors.cell_machine import CellController
from behaviors.scripted_pick_place import PickPlaceGeometry, scripted_pick_place
from devices.errors import DeviceError
from devices.zenoh_config import loopback_settings, make_zenoh_config
from sim_cell.cell import build_sim_cell
from sim_cell.scenes import item_in_container, item_is_resting, place_free_item

Printer = Callable[[str], None]


@dataclass
class ScriptedRunSummary:
    """The outcome of one scripted run, as written to ``summary.json``."""

    run_id: str
    success: bool
    item: str
    source: str
    target: str
    item_final_xyz_m: list[float]
    failure: str | None
    sim_time_s: float
    wall_time_s: float
    realtime_factor: float
    phases: list[str]


def free_zone_m(resolved: ResolvedTask) -> tuple[float, float]:
    """Half extents (x, y) around the source's floor centre where a top grasp clears the walls.

    The scoops close along the container's long side. A round item may lie anywhere the open
    fingers fit in that orientation; an elongated one sets the gripper's yaw itself, so it
    must lie where the open gripper fits in any yaw.
    """
    src = resolved.cell.container(resolved.task.source)
    g = resolved.cell.gripper
    item = resolved.items.get(resolved.task.item)
    sx, sy = sorted(src.inner_size_m or (0.0, 0.0), reverse=True)
    open_rad = g.open_angle_for_width(item.footprint_m[1] + 0.035)
    reach_along = (
        g.pivot_offset_m
        + (g.scoop_depth_m + 0.001 - g.pivot_offset_m) * math.cos(open_rad)
        + g.finger_drop_m * math.sin(open_rad)
    )
    reach_across = g.scoop_width_m / 2 + 0.008
    margin = 0.01
    if item.footprint_m[0] > 1.5 * item.footprint_m[1]:
        r = max(min(sx, sy) / 2 - math.hypot(reach_along, reach_across) - margin, 0.002)
        return (r / math.sqrt(2), r / math.sqrt(2))
    hx = max(sx / 2 - reach_along - margin, 0.002)
    hy = max(sy / 2 - reach_across - margin, 0.002)
    return (hx, hy) if (src.inner_size_m or (0, 0))[0] >= (src.inner_size_m or (0, 0))[1] else (hy, hx)


def run_scripted_task(
    resolved: ResolvedTask,
    runs_dir: Path,
    gui: bool = False,
    printer: Printer | None = None,
    camera_resolution: tuple[int, int] | None = None,
    via_zenoh: bool = True,
) -> ScriptedRunSummary:
    """Build the cell, seed the scene, run the skill, judge it by physics; write the run folder."""
    say = printer or (lambda line: print(line, file=sys.stderr))
    t_wall = time.perf_counter()
    task, cell = resolved.task, resolved.cell
    if camera_resolution is not None:
        cell = cell.model_copy(
            update={
                "camera": cell.camera.model_copy(
                    update={"width_px": camera_resolution[0], "height_px": camera_resolution[1]}
                )
            }
        )
    rng = np.random.default_rng(task.seed)
    sim = build_sim_cell(cell, resolved.items, seed=task.seed, gui=gui)
    # The devices are zenoh nodes hosted in this process; the skill reaches them through
    # zenoh clients only, exactly as it would reach real drivers. Loopback, no scouting.
    session = zenoh.open(make_zenoh_config(loopback_settings()))
    served = serve_sim_cell(
        session, resolved.cell.cell_id, sim, state_period_s=resolved.cell.zenoh.state_period_s
    )
    devices = connect_cell(session, resolved.cell.cell_id, call_timeout_s=resolved.cell.zenoh.call_timeout_s)
    # Benchmarks may call the sim backends directly to separate transport cost from physics.
    arm, gripper, camera = (
        (devices.arm, devices.gripper, devices.camera) if via_zenoh else (sim.arm, sim.gripper, sim.camera)
    )
    with RunLog(runs_dir) as log:
        log.write_config(resolved.as_dict())
        log.event(
            "run_started",
            task=task.task,
            seed=task.seed,
            item=task.item,
            source=task.source,
            target=task.target,
        )
        try:
            src = cell.container(task.source)
            dst = cell.container(task.target)
            item = place_free_item(sim.world, src, task.item, rng, free_zone_m(resolved))
            log.event("scene", item=item.name, xyz_m=sim.world.item_position(item).tolist())
            sim_t0 = sim.world.time_s
            t_wall = time.perf_counter()
            sx, sy = src.inner_size_m or (1.0, 0.0)
            geometry = PickPlaceGeometry(
                source_xy_m=(src.pose.xyz_m[0], src.pose.xyz_m[1]),
                source_floor_z_m=src.pose.xyz_m[2],
                target_xy_m=(dst.pose.xyz_m[0], dst.pose.xyz_m[1]),
                target_floor_z_m=dst.pose.xyz_m[2],
                T_tcp_camera=cell.gripper.T_tcp_camera(),
                max_opening_m=2 * cell.gripper.tip_half_opening_m(cell.gripper.max_open_rad),
                source_half_size_m=(max(sx, sy) / 2, min(sx, sy) / 2),
                source_floor_rgb=(src.rgba[0], src.rgba[1], src.rgba[2]),
                source_long_axis_yaw_rad=src.pose.rpy_rad[2] + (0.0 if sx >= sy else math.pi / 2),
            )

            # The cell machine frames the run: every transition is an event in the log.
            cell_sm = CellController(
                stop_arm=arm.stop,
                on_event=lambda e: log.event(
                    "transition", state=e["state"], sim_time_s=round(sim.world.time_s - sim_t0, 4)
                ),
            )

            def on_event(name: str, data: dict[str, Any]) -> None:
                t = sim.world.time_s - sim_t0
                log.event("phase", phase=name, sim_time_s=round(t, 4), **data)
                say(f"[{t:6.2f} s] {name}")
                if name == "above_source" and cell_sm.state == "homing":
                    cell_sm.homed()

            failure: str | None = None
            cell_sm.command("start")
            try:
                outcome = scripted_pick_place(
                    arm,
                    gripper,
                    camera,
                    np.asarray(cell.arm.home_q_rad),
                    resolved.items.get(task.item),
                    geometry,
                    on_event=on_event,
                )
                failure = outcome.failure
                phases = outcome.phases
                if outcome.completed:
                    cell_sm.finished()
                else:
                    cell_sm.command("abort")
                    cell_sm.stopped()
            except DeviceError as e:
                failure = f"{type(e).__name__}: {e}"
                phases = []
                log.event("fault", error=failure)
                say(f"fault: {failure}")
                cell_sm.fault()
            sim.world.run_until(lambda: item_is_resting(sim.world, item), 2.0)
            placed = item_in_container(sim.world, item, dst)
            final = sim.world.item_position(item).tolist()
            sim_time = sim.world.time_s - sim_t0
            wall = time.perf_counter() - t_wall
            if not placed and failure is None:
                failure = "the item did not end up in the target container"
            summary = ScriptedRunSummary(
                run_id=log.run_id,
                success=placed,
                item=task.item,
                source=task.source,
                target=task.target,
                item_final_xyz_m=[round(v, 4) for v in final],
                failure=failure,
                sim_time_s=round(sim_time, 3),
                wall_time_s=round(wall, 3),
                realtime_factor=round(sim_time / wall, 2) if wall > 0 else 0.0,
                phases=phases,
            )
            log.event("run_finished", success=placed, failure=failure, item_final_xyz_m=final)
            log.write_summary(asdict(summary))
        finally:
            devices.disconnect()
            served.close()
            session.close()
            sim.close()
    return summary
