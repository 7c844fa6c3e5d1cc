"""The primitives system (ch. 4) on the simulated SSG bench: one grasp of one placed object
with a ``GraspChooser`` (a synthetic user, or the learned primitives), its frames recorded and
the physics' verdict at the drop-off. It lives in the composition root because it joins two
systems: the bench (world, judge, drop-off) is the scoop-grasp system's."""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.app.config.objects import load_object_set
from scoopcell.app.config.primitives_grasp import grasp_settings
from scoopcell.app.primitives.dataset import Episode
from scoopcell.app.primitives.recorder import FrameRecorder
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.behaviors.primitives.executor import PrimitiveGraspReport
from scoopcell.behaviors.primitives.order import run_primitive_grasp
from scoopcell.devices.interfaces import Arm, ScoopHand
from scoopcell.planners.primitives.choice import GraspChooser
from scoopcell.planners.primitives.pregrasp import pose_vector
from scoopcell.sim_cell.physics_world import PhysicsWorld
from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell

ChooserFactory = Callable[[Arm, ScoopHand, PhysicsWorld], GraspChooser]


@dataclass(frozen=True)
class Placement:
    """Where an object is put: its centre's offset from the bench's object area (m) and its
    yaw (rad)."""

    dx_m: float
    dy_m: float
    yaw_rad: float

    @classmethod
    def draw(cls, rng: np.random.Generator, jitter_m: float) -> Placement:
        """A seeded placement within ``jitter_m`` of the object area, any yaw."""
        dx, dy = rng.uniform(-jitter_m, jitter_m, 2)
        return cls(float(dx), float(dy), float(rng.uniform(-math.pi, math.pi)))


@dataclass
class BenchGrasp:
    """One grasp on the bench: the executor's report and, when recorded, the episode."""

    report: PrimitiveGraspReport
    episode: Episode | None
    sim_time_s: float


def grasp_on_bench(
    cell_path: Path,
    objects_path: Path,
    object_name: str,
    placement: Placement,
    chooser: GraspChooser | ChooserFactory,
    seed: int,
    primitive_index: int | None = None,
    fps: float | None = None,
    user: str = "",
    source: str = "synthetic",
    gui: bool = False,
) -> BenchGrasp:
    """Build the bench (``gui``: in a PyBullet window), put the object down, run the grasp with
    ``chooser`` (or the one a factory makes from the bench's arm, hand and world); with
    ``fps``, record its frames into an ``Episode`` (the strategy is the chooser's choice)."""
    cell = load_ssg_cell(cell_path)
    obj = load_object_set(objects_path)[object_name]
    sim = build_ssg_sim_cell(cell, seed=seed, gui=gui)
    try:
        w = sim.world
        area = cell.object_area_xy_m
        placed = w.place_object(
            obj, (area[0] + placement.dx_m, area[1] + placement.dy_m), placement.yaw_rad, obj.friction or 0.5
        )
        w.step(120)  # settle
        floor_z = cell.container(cell.dropoff).pose.xyz_m[2]

        def held() -> bool:
            return w.held_in_hand(placed, sim.arm.tcp_pose()[:3, 3], floor_z)

        rec = FrameRecorder(sim.arm.tcp_pose, sim.hand.state, lambda: w.time_s)
        if fps is not None:
            w.add_step_hook(rec.sample, 1.0 / fps)

        def on_event(name: str, data: dict[str, Any]) -> None:
            if name == "path_started":  # a chooser's path: the reach begins at its first pose
                rec.mark_reach_start()
            elif name == "path_end":  # the chosen path's end: the executor's own slide on follows
                rec.mark()
            elif name == "primitive_grasp_state" and data["outcome"] == "succeeded":
                if data["state"] == "perceive":  # an operator's reach begins as the grasp does
                    rec.mark_reach_start()
                elif data["state"] == "approach" and rec.pregrasp_frame is None:
                    rec.mark()
                elif data["state"] == "carry":
                    rec.stop()

        report = run_primitive_grasp(
            sim.arm,
            sim.hand,
            sim.camera,
            chooser(sim.arm, sim.hand, w) if callable(chooser) else chooser,
            grasp_settings(cell, seed, primitive_index),
            tuple(cell.arm.home_q_rad),
            object_name,
            on_event=on_event,
            held=held,
            clock=lambda: w.time_s,
        )
        episode = _episode(report, rec, obj.name, obj.shape_class, user, source) if fps is not None else None
        return BenchGrasp(report, episode, w.time_s)
    finally:
        sim.close()


def _episode(
    report: PrimitiveGraspReport, rec: FrameRecorder, name: str, shape: str | None, user: str, source: str
) -> Episode | None:
    """The recorded grasp as an episode (None where it never reached its pre-grasp)."""
    if rec.pregrasp_frame is None or report.frame is None or report.choice is None:
        return None
    t, state = rec.arrays()
    T_wo = report.frame.T_world_object
    k = rec.pregrasp_frame
    T_wh = np.eye(4)
    T_wh[:3, :3] = Rotation.from_quat(state[k, 3:7]).as_matrix()
    T_wh[:3, 3] = state[k, :3]
    p = pose_vector(np.linalg.inv(T_wo) @ T_wh, (float(state[k, 7]), float(state[k, 8])))
    return Episode(
        object=name,
        shape_class=shape,
        source=source,
        user=user,
        strategy=report.choice.strategy if source == "synthetic" else None,
        held=report.held_at_dropoff is True,
        timestamps_s=t,
        state=state,
        pregrasp_frame=k,
        reach_start_frame=rec.reach_start_frame,
        T_world_object=T_wo,
        lwh_m=report.frame.lwh_m,
        pregrasp=p,
        cloud_world_m=np.asarray(
            report.cloud_world_m if report.cloud_world_m is not None else np.zeros((0, 3))
        ),
    )
