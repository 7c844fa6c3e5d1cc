"""``scoopcell run``: a tray order in the simulated cell, through zenoh device clients, with a
run folder and a physical judgement of where every item ended up."""

from __future__ import annotations

import math
import sys
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import zenoh

from app.config import SIM_LAYOUTS, ResolvedTask, TrayTask
from app.run_log import RunLog
from app.sim_service import connect_cell, serve_sim_cell
from behaviors.cell_machine import CellController
from behaviors.place_skills import TargetContainer
from behaviors.scan import SourceContainer
from behaviors.strategy_choice import choose_place
from behaviors.tray_assembly import OrderLine, TrayAssembly, TrayCell, TrayReport, TraySettings
from devices.zenoh_config import ZenohSettings, loopback_settings, make_zenoh_config
from planners.cell_spec import CellSpec, ContainerSpec, ItemCatalogue
from sim_cell.cell import build_sim_cell
from sim_cell.scenes import item_in_container, item_is_resting, spawn_pick_condition, spawn_scattered
from sim_cell.world import SimWorld, SpawnedItem

Printer = Callable[[str], None]


def source_container(c: ContainerSpec) -> SourceContainer:
    """A box container of the cell config as the pick skills see it."""
    sx, sy = c.inner_size_m or (0.0, 0.0)
    return SourceContainer(
        name=c.name,
        centre_xy_m=(c.pose.xyz_m[0], c.pose.xyz_m[1]),
        floor_z_m=c.pose.xyz_m[2],
        half_size_m=(max(sx, sy) / 2, min(sx, sy) / 2),
        long_axis_yaw_rad=c.pose.rpy_rad[2] + (0.0 if sx >= sy else math.pi / 2),
        floor_rgb=(c.rgba[0], c.rgba[1], c.rgba[2]),
        wall_height_m=c.wall_height_m,
    )


def tray_cell(cell: CellSpec, items: ItemCatalogue) -> TrayCell:
    """The executor's view of a cell config: sources, targets with their place strategies."""
    sources = {c.name: source_container(c) for c in cell.containers if c.role == "source" and c.kind == "box"}
    targets = {c.name: TargetContainer.from_spec(c) for c in cell.containers if c.role == "target"}
    return TrayCell(
        home_q_rad=tuple(cell.arm.home_q_rad),
        gripper=cell.gripper,
        T_tcp_camera=cell.gripper.T_tcp_camera(),
        sources=sources,
        targets=targets,
        place_strategies={
            c.name: choose_place(c, cell.gripper) for c in cell.containers if c.role == "target"
        },
        items=items,
    )


def fill_sources(
    world: SimWorld, task: TrayTask, cell: CellSpec, rng: np.random.Generator
) -> dict[str, list[SpawnedItem]]:
    """Spawn what each source container of the task holds, in its layout; returns the items
    per source."""
    out: dict[str, list[SpawnedItem]] = {}
    for name, fill in task.sources.items():
        if fill.layout == "scattered":
            out[name] = spawn_scattered(world, cell.container(name), fill.item, fill.count, rng)
        else:
            condition = SIM_LAYOUTS[fill.layout][0]
            out[name] = spawn_pick_condition(
                world, cell.container(name), fill.item, condition, rng, cell.gripper
            )
    return out


def where_is(world: SimWorld, item: SpawnedItem, cell: CellSpec) -> str:
    """The container an item rests in, ``gripper`` if it is still held, else ``dropped``."""
    for c in cell.containers:
        if item_in_container(world, item, c):
            return c.name
    if world.bc.getContactPoints(bodyA=item.body, bodyB=world.robot):
        return "gripper"
    return "dropped"


@dataclass
class TrayRunSummary:
    """The outcome of one tray run, as written to ``summary.json``."""

    run_id: str
    success: bool
    final_state: str
    placed: dict[str, dict[str, int]]  # target → item → count found there by the physics
    order: list[dict[str, Any]]  # each line with wanted / placed (physics) / controller's count
    not_done: list[str]
    items_final: dict[str, str]  # item body name → where it ended
    cycle_s: list[float]
    sim_time_s: float
    wall_time_s: float
    realtime_factor: float
    notes: list[str] = field(default_factory=list)


def order_lines(resolved: ResolvedTask) -> list[OrderLine]:
    """The task's order with each line's source container resolved."""
    t = resolved.task
    return [OrderLine(o.item, o.count, t.source_of(o.item), o.target, o.per_grasp) for o in t.order]


def run_tray_task(
    resolved: ResolvedTask,
    runs_dir: Path,
    gui: bool = False,
    printer: Printer | None = None,
    via_zenoh: bool = True,
    on_controller: Callable[[CellController], None] | None = None,
    camera_resolution: tuple[int, int] | None = None,
    zenoh_settings: ZenohSettings | None = None,
) -> TrayRunSummary:
    """Build the sim cell, fill the sources, work the order, judge it; write the run folder.

    ``on_controller`` gets the cell controller before the run starts (a supervisor's handle:
    pause, resume, abort and estop may come from any thread). Every event also goes out on
    ``scoopcell/<cell_id>/events``; ``zenoh_settings`` says where this run's session meets
    others (default: a loopback peer of its own)."""
    say = printer or (lambda line: print(line, file=sys.stderr))
    task, cell = resolved.task, resolved.cell
    if camera_resolution is not None:  # benchmarks: the cost of a bigger palm-camera frame
        cam = cell.camera.model_copy(
            update={"width_px": camera_resolution[0], "height_px": camera_resolution[1]}
        )
        cell = cell.model_copy(update={"camera": cam})
    rng = np.random.default_rng(task.seed)
    sim = build_sim_cell(cell, resolved.items, seed=task.seed, gui=gui)
    session = zenoh.open(make_zenoh_config(zenoh_settings or loopback_settings()))
    served = serve_sim_cell(session, cell.cell_id, sim, state_period_s=cell.zenoh.state_period_s)
    devices = connect_cell(session, cell.cell_id, call_timeout_s=cell.zenoh.call_timeout_s)
    arm, gripper, camera = (
        (devices.arm, devices.gripper, devices.camera) if via_zenoh else (sim.arm, sim.gripper, sim.camera)
    )
    summary: TrayRunSummary
    # Every event of the run also goes out on zenoh, for a supervisor watching the cell.
    events_pub = session.declare_publisher(f"scoopcell/{cell.cell_id}/events")
    with RunLog(runs_dir) as log:
        log.listeners.append(lambda line: events_pub.put(line.encode()))
        log.write_config(resolved.as_dict())
        lines = order_lines(resolved)
        log.event("run_started", task=task.task, seed=task.seed, order=[asdict(line) for line in lines])
        try:
            spawned: list[SpawnedItem] = []
            for name, got in fill_sources(sim.world, task, cell, rng).items():
                spawned += got
                log.event(
                    "scene",
                    source=name,
                    item=task.sources[name].item,
                    xyz_m=[np.round(sim.world.item_position(i), 4).tolist() for i in got],
                )
            sim_t0 = sim.world.time_s
            t_wall = time.perf_counter()

            def t_sim() -> float:
                return round(sim.world.time_s - sim_t0, 3)

            def on_cell_event(e: dict[str, Any]) -> None:
                log.event(e["kind"], state=e["state"], sim_time_s=t_sim())
                if e["kind"] == "transition":
                    say(f"[{t_sim():7.2f} s] {e['state']}")

            def on_event(name: str, data: dict[str, Any]) -> None:
                log.event(name, sim_time_s=t_sim(), **data)
                if name in ("strategy", "placed", "fault", "line_given_up", "pick_failed", "in_hand"):
                    detail = ", ".join(f"{k}={v}" for k, v in data.items() if k in _SHOWN)
                    say(f"[{t_sim():7.2f} s]   {name}: {detail}")

            controller = CellController(stop_arm=arm.stop, on_event=on_cell_event)
            if on_controller is not None:
                on_controller(controller)
            settings = TraySettings(max_retries=task.retries, time_limit_s=600.0)
            executor = TrayAssembly(
                arm,
                gripper,
                camera,
                tray_cell(cell, resolved.items),
                lines,
                controller,
                settings,
                on_event,
                clock=lambda: sim.world.time_s,
            )
            report = executor.run()
            sim.world.run_until(lambda: all(item_is_resting(sim.world, i) for i in spawned), 2.0)
            summary = _judge(log.run_id, resolved, sim.world, spawned, report, lines)
            summary.sim_time_s = t_sim()
            summary.wall_time_s = round(time.perf_counter() - t_wall, 3)
            summary.realtime_factor = round(summary.sim_time_s / max(summary.wall_time_s, 1e-9), 2)
            log.event(
                "run_finished", success=summary.success, placed=summary.placed, not_done=summary.not_done
            )
            log.write_summary(asdict(summary))
        finally:
            events_pub.undeclare()
            devices.disconnect()
            served.close()
            session.close()
            sim.close()
    return summary


_SHOWN = ("pick", "reason", "item", "target", "strategy", "count", "error", "not_done", "held", "state")


def _judge(
    run_id: str,
    resolved: ResolvedTask,
    world: SimWorld,
    spawned: list[SpawnedItem],
    report: TrayReport,
    lines: list[OrderLine],
) -> TrayRunSummary:
    cell = resolved.cell
    final = {i.name: where_is(world, i, cell) for i in spawned}
    placed: dict[str, dict[str, int]] = {}
    for i in spawned:
        place = final[i.name]
        c = next((c for c in cell.containers if c.name == place), None)
        if c is not None and c.role == "target":
            placed.setdefault(place, {}).setdefault(i.kind, 0)
            placed[place][i.kind] += 1
    order = []
    not_done = []
    used: dict[tuple[str, str], int] = {}
    for line, prog in zip(lines, report.lines, strict=True):
        there = placed.get(line.target, {}).get(line.item, 0) - used.get((line.target, line.item), 0)
        got = max(0, min(there, line.count))
        used[(line.target, line.item)] = used.get((line.target, line.item), 0) + got
        order.append(
            {
                "item": line.item,
                "target": line.target,
                "wanted": line.count,
                "placed": got,
                "controller_placed": prog.placed,
                "attempts": prog.attempts,
                "notes": prog.notes,
            }
        )
        if got < line.count:
            not_done.append(f"{line.count - got} of {line.count} {line.item} into {line.target}")
    for target, kinds in placed.items():
        for kind, n in kinds.items():
            wanted = sum(line.count for line in lines if line.item == kind and line.target == target)
            if n > wanted:  # a tray with too much on it is as wrong as one with too little
                not_done.append(f"{n - wanted} {kind} too many in {target}")
    return TrayRunSummary(
        run_id=run_id,
        success=not not_done and report.final_state == "done",
        final_state=report.final_state,
        placed=placed,
        order=order,
        not_done=not_done,
        items_final=final,
        cycle_s=[round(c, 3) for c in report.cycle_s],
        sim_time_s=0.0,
        wall_time_s=0.0,
        realtime_factor=0.0,
    )
