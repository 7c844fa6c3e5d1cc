"""``scoopcell run``: a tray order in the simulated cell, through zenoh device clients, with a
run folder and a physical judgement of where every item ended up."""

from __future__ import annotations

import contextlib
import dataclasses
import json
import math
import sys
import time
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import zenoh

from scoopcell.app.config.loading import CellFile
from scoopcell.app.runs.recording import RecordingCamera, RunRecording
from scoopcell.app.runs.recording_sources import DeviceStreamRecorder, open_run_recording, record_sim_world
from scoopcell.app.runs.run_log import RunLog
from scoopcell.app.services.cell_service import cell_event_logger, ignoring_device_errors
from scoopcell.app.tray.resume import ResumePoint
from scoopcell.app.tray.sim_service import CellClients, connect_cell, serve_sim_cell
from scoopcell.app.tray.task import SIM_LAYOUTS, ResolvedTask, SourceFill, TrayTask
from scoopcell.behaviors.cell_machine import CellController
from scoopcell.behaviors.tray.executor import (
    LineProgress,
    OrderLine,
    TrayAssembly,
    TrayCell,
    TrayReport,
    TraySettings,
)
from scoopcell.behaviors.tray.machine import TRAY_MACHINE
from scoopcell.behaviors.tray.place_skills import TargetContainer
from scoopcell.behaviors.tray.scan import SourceContainer
from scoopcell.behaviors.tray.strategy_choice import choose_place
from scoopcell.devices.zenoh_config import ZenohSettings, loopback_settings, make_zenoh_config
from scoopcell.planners.specs import BoxObstacleSpec, ContainerSpec
from scoopcell.planners.tray.cell_spec import CellSpec, ItemCatalogue
from scoopcell.sim_cell.tray.cell import SimCell, build_sim_cell
from scoopcell.sim_cell.tray.scenes import (
    item_in_container,
    item_is_resting,
    spawn_pick_condition,
    spawn_scattered,
)
from scoopcell.sim_cell.tray.world import SimWorld, SpawnedItem

Printer = Callable[[str], None]

ROOF_SEARCH_M = 0.6  # a board higher than this over a container's floor leaves a top-down reach


def source_container(
    c: ContainerSpec, furniture: Sequence[BoxObstacleSpec] = (), base_xy_m: tuple[float, float] = (0.0, 0.0)
) -> SourceContainer:
    """A box container of the cell config as the pick skills see it. A furniture box over its
    floor's centre, lower than ``ROOF_SEARCH_M`` above the floor, roofs it: it is reached from
    the side that faces the robot's base (``base_xy_m``, world)."""
    sx, sy = c.inner_size_m or (0.0, 0.0)
    long_yaw = c.pose.rpy_rad[2] + (0.0 if sx >= sy else math.pi / 2)
    cx, cy, floor_z = c.pose.xyz_m
    roofs = [
        b
        for b in furniture
        if abs(b.pose.xyz_m[0] - cx) < b.size_m[0] / 2
        and abs(b.pose.xyz_m[1] - cy) < b.size_m[1] / 2
        and floor_z + c.wall_height_m < b.pose.xyz_m[2] - b.size_m[2] / 2 < floor_z + ROOF_SEARCH_M
    ]
    roof = min(roofs, key=lambda b: b.pose.xyz_m[2]) if roofs else None
    to_base = np.array([base_xy_m[0] - cx, base_xy_m[1] - cy])
    sides = [
        np.array([math.cos(long_yaw + k * math.pi / 2), math.sin(long_yaw + k * math.pi / 2)])
        for k in range(4)
    ]
    open_side = max(sides, key=lambda n: float(n @ to_base))
    edge_in = 0.0
    if roof is not None:  # the board's (axis-aligned) edge nearest the open side, along the way in
        half = np.asarray(roof.size_m[:2]) / 2
        offset = np.asarray(roof.pose.xyz_m[:2]) - np.array([cx, cy])
        edge_in = float(-open_side @ offset - np.abs(open_side) @ half)
    return SourceContainer(
        name=c.name,
        centre_xy_m=(cx, cy),
        floor_z_m=floor_z,
        half_size_m=(max(sx, sy) / 2, min(sx, sy) / 2),
        long_axis_yaw_rad=long_yaw,
        floor_rgb=(c.rgba[0], c.rgba[1], c.rgba[2]),
        wall_height_m=c.wall_height_m,
        roof_z_m=roof.pose.xyz_m[2] - roof.size_m[2] / 2 if roof is not None else None,
        reach_in_xy=(float(-open_side[0]), float(-open_side[1])),
        roof_edge_in_m=edge_in,
    )


def tray_cell(cell: CellSpec, items: ItemCatalogue) -> TrayCell:
    """The executor's view of a cell config: sources, targets with their place strategies."""
    base_xy = (cell.arm.base_pose.xyz_m[0], cell.arm.base_pose.xyz_m[1])
    sources = {
        c.name: source_container(c, cell.furniture, base_xy)
        for c in cell.containers
        if c.role == "source" and c.kind == "box"
    }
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
    world: SimWorld, sources: dict[str, SourceFill], cell: CellSpec, rng: np.random.Generator
) -> dict[str, list[SpawnedItem]]:
    """Spawn what each source container holds (a task's ``sources``), in its layout; returns
    the items per source."""
    out: dict[str, list[SpawnedItem]] = {}
    for name, fill in sources.items():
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


def begin_run(
    log: RunLog,
    resolved: ResolvedTask,
    lines: list[OrderLine],
    devices: dict[str, Any],
    resume: ResumePoint | None = None,
) -> None:
    """Write what a run's folder starts with: for a fresh run the fully resolved config (and
    how its devices are reached) and ``run_started`` with the order; for a resumed one
    ``run_resumed`` with where it was interrupted and what is left."""
    if resume is None:
        log.write_config({**resolved.as_dict(), "devices": devices})
        log.event(
            "run_started",
            task=resolved.task.kind,
            seed=resolved.task.seed,
            order=[asdict(line) for line in lines],
        )
    else:
        log.event(
            "run_resumed",
            interrupted_state=resume.interrupted_state,
            placed=[p.placed for p in resume.progress],
            remaining=resume.remaining,
        )


def execute_order(
    resolved: ResolvedTask,
    lines: list[OrderLine],
    devices: CellClients,
    log: RunLog,
    controller: CellController,
    settings: TraySettings,
    clock: Callable[[], float],
    say: Printer,
    resume: ResumePoint | None = None,
    on_progress: Callable[[list[LineProgress]], None] | None = None,
) -> TrayReport:
    """Work ``lines`` with the cell's devices under ``controller``, every event into ``log``
    (and its listeners); ``resume`` continues a crashed run's order. Blocks until the cell
    rests (done, idle; estopped only when the settings do not wait under a supervisor).
    ``on_progress`` gets the executor's live progress list once, before it starts."""
    t0 = clock()

    def t_cell() -> float:
        return round(clock() - t0, 3)

    def on_event(name: str, data: dict[str, Any]) -> None:
        log.event(name, sim_time_s=t_cell(), **data)
        if name in _SAID:
            detail = ", ".join(f"{k}={v}" for k, v in data.items() if k in _SHOWN)
            say(f"[{t_cell():7.2f} s]   {name}: {detail}")

    executor = TrayAssembly(
        devices.arm,
        devices.gripper,
        devices.camera,
        tray_cell(resolved.cell, resolved.items),
        lines,
        controller,
        settings,
        on_event,
        clock=clock,
        progress=resume.progress if resume else None,
        resuming=resume is not None,
        interrupted_state=resume.interrupted_state if resume else None,
        in_hand=resume.in_hand if resume else 0,
    )
    if on_progress is not None:
        on_progress(executor.progress)
    return executor.run()


def run_tray_task(
    resolved: ResolvedTask,
    runs_dir: Path,
    gui: bool = False,
    printer: Printer | None = None,
    via_zenoh: bool = True,
    on_controller: Callable[[CellController], None] | None = None,
    camera_resolution: tuple[int, int] | None = None,
    zenoh_settings: ZenohSettings | None = None,
    connect: list[str] | None = None,
    resume: ResumePoint | None = None,
    record: bool = False,
) -> TrayRunSummary:
    """Work a tray order; write the run folder; judge where every item ended up. By default the simulated cell is built in this process (its nodes still reached through
    zenoh clients); with ``connect`` the devices are served elsewhere (``scoopcell sim`` or
    ``scoopcell device``) and the judge asks the sim's ``sim/items`` key, or reports the
    controller's own counts. ``resume`` continues a crashed run in its folder with its devices.
    ``on_controller`` gets the cell controller first (a supervisor's handle, any thread). Every
    event also goes out on ``scoopcell/<cell_id>/events``; ``zenoh_settings``: where this run's
    session meets others (default: a loopback peer of its own). ``record``: a rerun recording
    in the run folder (``recording.rrd``; app/runs/recording.py says what it holds)."""
    say = printer or (lambda line: print(line, file=sys.stderr))
    if resume is not None:
        resolved = resume.resolved
        connect = connect or list(resume.devices.get("connect", []))
    task, cell = resolved.task, _with_camera_resolution(resolved.cell, camera_resolution)
    sim = None if connect else build_sim_cell(cell, resolved.items, seed=task.seed, gui=gui)
    z = (zenoh_settings or loopback_settings()).with_endpoints(connect=connect)
    with contextlib.ExitStack() as stack:  # unwound in reverse: clients, log, nodes, session, world
        if sim is not None:
            stack.callback(sim.close)
        session = stack.enter_context(zenoh.open(make_zenoh_config(z)))
        if sim is not None:
            served = serve_sim_cell(session, cell.cell_id, sim, state_period_s=cell.zenoh.state_period_s)
            stack.callback(served.close)
        events_pub = session.declare_publisher(f"scoopcell/{cell.cell_id}/events")
        stack.callback(events_pub.undeclare)
        log = stack.enter_context(RunLog.reopen(resume.run_dir) if resume is not None else RunLog(runs_dir))
        clients = connect_cell(session, cell.cell_id, call_timeout_s=cell.zenoh.call_timeout_s)
        stack.callback(clients.disconnect)
        devices = clients
        if sim is not None and not via_zenoh:
            devices = CellClients(sim.arm, sim.gripper, sim.camera, sim.ft)  # type: ignore[arg-type]
        log.listeners.append(lambda line: events_pub.put(line.encode()))
        recording = open_run_recording(stack, log) if record else None
        if recording is not None:
            devices = _with_recorded_camera(devices, recording)
            say(f"recording to {recording.path}")
        lines = resume.lines if resume is not None else order_lines(resolved)
        begin_run(log, resolved, lines, {"in_process": sim is not None, "connect": connect or []}, resume)
        spawned = _spawn_scene(sim, task, cell, log) if sim is not None else []
        before = None if sim is not None else _served_items_at_start(session, cell.cell_id, log.dir, resume)
        clock: Callable[[], float] = (lambda: sim.world.time_s) if sim is not None else time.monotonic
        if recording is not None:  # the world itself, or what the device nodes publish
            if sim is not None:
                record_sim_world(recording, sim.world, sim.arm.tcp_pose)
            else:
                stack.callback(DeviceStreamRecorder(session, cell.cell_id, recording, clock).close)
        t_start, t_wall = clock(), time.perf_counter()
        controller = CellController(
            stop_arm=ignoring_device_errors(devices.arm.stop),
            task_machine=TRAY_MACHINE,
            on_event=cell_event_logger(log, clock, say),
        )
        if on_controller is not None:
            on_controller(controller)
        settings = TraySettings(max_retries=task.retries, time_limit_s=600.0, autonomy=task.autonomy.policy())
        report = execute_order(resolved, lines, devices, log, controller, settings, clock, say, resume)
        if sim is not None:
            sim.world.run_until(lambda: all(item_is_resting(sim.world, i) for i in spawned), 2.0)
            where: dict[str, Any] | None = items_report(sim.world, spawned, cell)
        else:
            where = remote_items_report(session, cell.cell_id)
        summary = summarise_run(log.run_id, resolved, where, report, lines, before)
        summary.sim_time_s = round(clock() - t_start, 3)
        summary.wall_time_s = round(time.perf_counter() - t_wall, 3)
        summary.realtime_factor = round(summary.sim_time_s / max(summary.wall_time_s, 1e-9), 2)
        log.event("run_finished", success=summary.success, placed=summary.placed, not_done=summary.not_done)
        log.write_summary(asdict(summary))
    return summary


def _served_items_at_start(
    session: zenoh.Session, cell_id: str, run_dir: Path, resume: ResumePoint | None
) -> dict[str, Any] | None:
    """A served sim holds what earlier runs placed: its items report when this order began
    (noted in the run folder; a resumed run reads it back), to judge this order alone."""
    at_start = read_items_at_start(run_dir) if resume is not None else None
    if at_start is None:
        at_start = note_items_at_start(run_dir, remote_items_report(session, cell_id))
    return at_start if at_start.get("items") is not None else None


def _with_recorded_camera(devices: CellClients, recording: RunRecording) -> CellClients:
    """The devices with their camera's frames recorded as the controller reads them."""
    # a Camera all the same: the executor reads it through the Protocol
    return dataclasses.replace(devices, camera=RecordingCamera(devices.camera, recording))  # type: ignore[arg-type]


def _with_camera_resolution(cell: CellFile, resolution: tuple[int, int] | None) -> CellFile:
    """The cell with its palm camera at ``resolution`` (px; benchmarks: the cost of a bigger frame)."""
    if resolution is None:
        return cell
    cam = cell.camera.model_copy(update={"width_px": resolution[0], "height_px": resolution[1]})
    return cell.model_copy(update={"camera": cam})


def _spawn_scene(sim: SimCell, task: TrayTask, cell: CellFile, log: RunLog) -> list[SpawnedItem]:
    """Fill the sources as the task says (seeded), logging where each item lies."""
    spawned: list[SpawnedItem] = []
    for name, got in fill_sources(sim.world, task.sources, cell, np.random.default_rng(task.seed)).items():
        spawned += got
        log.event(
            "scene",
            source=name,
            item=task.sources[name].item,
            xyz_m=[np.round(sim.world.item_position(i), 4).tolist() for i in got],
        )
    return spawned


def items_report(world: SimWorld, spawned: list[SpawnedItem], cell: CellSpec) -> dict[str, Any]:
    """Where every item is, judged by the physics, and the world's clock:
    ``{"items": [{"name", "kind", "where"}], "sim_time_s"}``."""
    return {
        "items": [{"name": i.name, "kind": i.kind, "where": where_is(world, i, cell)} for i in spawned],
        "sim_time_s": round(world.time_s, 4),
    }


def remote_items_report(
    session: zenoh.Session, cell_id: str, timeout_s: float = 5.0
) -> dict[str, Any] | None:
    """A simulated cell's own ``sim/items`` answer, None when nothing answers (a real cell)."""
    for reply in session.get(f"scoopcell/{cell_id}/sim/items", timeout=timeout_s):
        if reply.ok is not None:
            body = json.loads(reply.ok.payload.to_bytes())
            if body.get("ok"):
                return {"items": body["items"], "sim_time_s": body.get("sim_time_s")}
    return None


ITEMS_AT_START = "items_at_start.json"  # in the run folder: the judge's view when the order began


def note_items_at_start(run_dir: Path, where: dict[str, Any] | None) -> dict[str, Any]:
    """Write what the judge saw when the order began (None: no judge), with the wall clock,
    into the run folder (a resumed order is judged against it too); returns it."""
    record = {"wall_time": time.time(), **(where or {"items": None, "sim_time_s": None})}
    tmp = run_dir / (ITEMS_AT_START + ".tmp")
    tmp.write_text(json.dumps(record))
    tmp.replace(run_dir / ITEMS_AT_START)
    return record


def read_items_at_start(run_dir: Path) -> dict[str, Any] | None:
    """What ``note_items_at_start`` wrote, None when the run folder has none."""
    path = run_dir / ITEMS_AT_START
    return json.loads(path.read_text()) if path.exists() else None


def time_summary(
    summary: TrayRunSummary, at_start: dict[str, Any] | None, where: dict[str, Any] | None
) -> None:
    """Fill the summary's times from the start record and the judge's last report: the sim's
    clock when a sim answered both times, else the wall clock (a real cell's time is the wall's)."""
    if at_start is None:
        return
    wall_s = time.time() - float(at_start["wall_time"])
    t0, t1 = at_start.get("sim_time_s"), (where or {}).get("sim_time_s")
    sim_s = float(t1) - float(t0) if t0 is not None and t1 is not None else wall_s
    summary.sim_time_s = round(sim_s, 3)
    summary.wall_time_s = round(wall_s, 3)
    summary.realtime_factor = round(sim_s / max(wall_s, 1e-9), 2)


_SAID = (
    "strategy",
    "placed",
    "fault",
    "line_given_up",
    "pick_failed",
    "in_hand",
    "gate_waiting",
    "recovered",
)
_SHOWN = ("pick", "reason", "item", "target", "strategy", "count", "error", "not_done", "held", "state")


def summarise_run(
    run_id: str,
    resolved: ResolvedTask,
    where: dict[str, Any] | None,
    report: TrayReport,
    lines: list[OrderLine],
    before: dict[str, Any] | None = None,
) -> TrayRunSummary:
    """The summary from where the items really are (``where``: an items report), or from the
    controller's own counts when no judge answered. ``before``: the items report when the
    order started; the order is then judged on its own — only items it brought into a target
    count, not what the targets held from earlier orders."""
    cell = resolved.cell
    notes: list[str] = []
    placed: dict[str, dict[str, int]] = {}
    was = {i["name"]: i["where"] for i in before["items"]} if before is not None else {}
    if where is None:
        notes.append("no physics judge answered: placed counts are the controller's")
        final: dict[str, str] = {}
        for line, prog in zip(lines, report.lines, strict=True):
            placed.setdefault(line.target, {}).setdefault(line.item, 0)
            placed[line.target][line.item] += prog.placed
    else:
        final = {i["name"]: i["where"] for i in where["items"]}
        for i in where["items"]:
            c = next((c for c in cell.containers if c.name == i["where"]), None)
            if c is not None and c.role == "target" and was.get(i["name"]) != c.name:
                placed.setdefault(i["where"], {}).setdefault(i["kind"], 0)
                placed[i["where"]][i["kind"]] += 1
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
        notes=notes,
    )
