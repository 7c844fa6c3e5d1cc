"""One simulated decluttering cell running actions: the camera's heightmap, a primitive
executed at a chosen action, the hand's verdict and the reward, the physics' verdict beside
it, and the scene's bookkeeping (what is left on the table, what is in the bin).

The policy decides from the heightmap alone; the world's own view of the objects serves the
experiment (when a scene is cleared, what the metrics count, how often the hand and the
physics disagree)."""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.app.declutter.scenes import PlacedEntry
from scoopcell.behaviors.declutter.parallel_jaw_primitives import (
    ParallelJawDeclutterPrimitives,
    ParallelJawDeclutterSettings,
)
from scoopcell.behaviors.declutter.primitives import DeclutterPrimitives
from scoopcell.behaviors.declutter.ssg_primitives import SsgDeclutterPrimitives, SsgDeclutterSettings
from scoopcell.devices.errors import MotionRejected
from scoopcell.devices.interfaces import Gripper, ScoopHand
from scoopcell.planners.declutter.actions import PixelAction
from scoopcell.planners.declutter.cell_spec import DeclutterCellSpec
from scoopcell.planners.declutter.heightmap import Heightmap, heightmap_changed, heightmap_from_rgbd
from scoopcell.planners.declutter.q_learning import GRASP_REWARD, PUSH_REWARD
from scoopcell.planners.declutter.reach import ReachCheck
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
from scoopcell.planners.objects import GraspObject
from scoopcell.sim_cell.declutter.cell import DeclutterSimCell, build_declutter_sim_cell

BIN_RELEASE_HEIGHT_M = 0.18


@dataclass(frozen=True)
class StepResult:
    """One executed action: the reward the learner gets (from the hand's verdict for a grasp,
    the heightmap's change for a push), the hand's and the physics' verdicts, whether the
    arm could run it, the object grasped (physics) and whether the scene is now clear."""

    action: PixelAction
    reward: float
    executed: bool
    motor_success: bool
    physics_success: bool
    changed: bool
    grasped: str | None
    cleared: bool
    reason: str | None = None
    details: dict[str, float] = field(default_factory=dict)


def bin_release_pose(cell: DeclutterCellSpec) -> np.ndarray:
    """T_world_tcp over the bin, on its workspace side, where the hand lets go."""
    T = np.eye(4)
    c = np.asarray(cell.bin.pose.xyz_m)
    T[:3, 3] = [c[0], c[1] - 0.06, BIN_RELEASE_HEIGHT_M]
    if isinstance(cell.gripper, SoftScoopGripperSpec):
        T[:3, :3] = Rotation.from_euler("z", math.pi / 2).as_matrix()  # the scoop points into the bin
    else:
        T[:3, :3] = Rotation.from_euler("y", math.pi).as_matrix()
    return T


def make_primitives(cell: DeclutterCellSpec, sim: DeclutterSimCell) -> DeclutterPrimitives:
    """The primitives of the cell's gripper."""
    home, bin_T = tuple(cell.arm.home_q_rad), bin_release_pose(cell)
    g = cell.gripper
    if isinstance(g, SoftScoopGripperSpec):
        assert isinstance(sim.hand, ScoopHand)
        return SsgDeclutterPrimitives(sim.arm, sim.hand, g, SsgDeclutterSettings(home, bin_T))
    assert isinstance(sim.hand, Gripper)
    return ParallelJawDeclutterPrimitives(sim.arm, sim.hand, g, ParallelJawDeclutterSettings(home, bin_T))


class DeclutterSession:
    """A simulated cell, its primitives and the scene on its table."""

    def __init__(
        self,
        cell: DeclutterCellSpec,
        objects: dict[str, GraspObject],
        seed: int = 0,
        gui: bool = False,
        cache_dir: Path | None = None,
    ) -> None:
        self.cell, self.objects = cell, objects
        self.sim = build_declutter_sim_cell(cell, seed=seed, gui=gui, cache_dir=cache_dir)
        self.primitives = make_primitives(cell, self.sim)
        self.reach = ReachCheck(
            self.sim.kinematics,
            self.primitives.approach_pose,
            np.asarray(cell.arm.home_q_rad),
            cell.safety.workspace_min_m,
            cell.safety.workspace_max_m,
        )
        """Whether the arm would start an action (a ``QPolicy``'s ``feasible``)."""

    def close(self) -> None:
        """Release the physics."""
        self.sim.close()

    def reseed(self, seed: int) -> None:
        """Restart the cell's randomness (the depth camera's noise) from ``seed``: a run started
        after it goes the same way whatever ran before it in this session."""
        self.sim.camera.reseed(seed)

    # -- scenes -----------------------------------------------------------------------
    def _tidy(self) -> None:
        """Take out what lies in the bin or has left the table's workspace."""
        w = self.sim.world
        for o in list(w.objects):
            if w.in_bin(o) or not w.in_workspace(o, margin_m=0.05):
                w.remove_object(o)

    def drop_scene(
        self, objects: list[GraspObject], rng: np.random.Generator, area_fraction: float = 0.8
    ) -> None:
        """A new scene: the table cleared, ``objects`` dropped at random poses over the central
        ``area_fraction`` of the workspace."""
        self.sim.world.clear_objects()
        self.sim.world.drop_objects(objects, rng, area_fraction=area_fraction)
        self._tidy()

    def place_scene(self, entries: list[PlacedEntry]) -> None:
        """A test case: the table cleared, each entry's object put at its pose, left to settle."""
        w = self.sim.world
        w.clear_objects()
        for e in entries:
            q = Rotation.from_euler("xyz", e.euler_rad).as_quat()
            w.add_object(self.objects[e.name], np.asarray(e.position_m), q)
        w.advance(1.0)
        self._tidy()

    def scene_entries(self) -> list[PlacedEntry]:
        """The objects on the table now, as test-case entries."""
        out = []
        for o in self.sim.world.objects:
            p, q = self.sim.world.object_pose(o)
            e = Rotation.from_quat(q).as_euler("xyz")
            rgb = tuple(float(v) for v in o.obj.rgba[:3])
            out.append(PlacedEntry(o.obj.name, rgb, tuple(float(v) for v in p), tuple(float(v) for v in e)))  # type: ignore[arg-type]
        return out

    @property
    def objects_left(self) -> int:
        """How many objects are still on the table's workspace."""
        return len(self.sim.world.objects)

    # -- acting -----------------------------------------------------------------------
    def observe(self) -> Heightmap:
        """The heightmap of the camera's newest frame (the arm is home, out of view)."""
        f = self.sim.camera.read_rgbd()
        return heightmap_from_rgbd(
            f.image_bgr[:, :, ::-1], f.depth_m, f.intrinsics.matrix(), f.T_world_camera, self.cell.workspace
        )

    def execute(self, action: PixelAction, before: Heightmap) -> tuple[StepResult, Heightmap]:
        """Run ``action`` from the state ``before``; the step's result and the next heightmap."""
        w = self.sim.world
        reason: str | None = None
        try:
            out = (
                self.primitives.grasp(action, before)
                if action.primitive == "grasp"
                else self.primitives.push(action, before)
            )
        except MotionRejected as e:  # a refused move inside the primitive: the hand backs off
            out = None
            reason = f"move refused: {e}"
        held = (
            [o for o in w.objects if w.held(o, self.primitives.tcp_m())]
            if action.primitive == "grasp"
            else []
        )
        motor = bool(out is not None and out.motor_success)
        self.primitives.release(over_bin=motor)
        arm_reset = False
        try:
            self.primitives.home()
        except MotionRejected:  # no path home from here: the experimenter puts the arm back
            w.reset_arm_home()
            self.sim.arm.hold_current()
            arm_reset = True
        grasped = held[0].obj.name if held and any(w.in_bin(o) for o in held) else None
        self._tidy()
        after = self.observe()
        changed = heightmap_changed(before, after)
        reward = (
            (GRASP_REWARD if motor else 0.0)
            if action.primitive == "grasp"
            else (PUSH_REWARD if changed else 0.0)
        )
        result = StepResult(
            action=action,
            reward=reward,
            executed=out is not None and out.executed,
            motor_success=motor,
            physics_success=bool(held),
            changed=changed,
            grasped=grasped,
            cleared=self.objects_left == 0,
            reason=reason if out is None else out.reason,
            details={**({} if out is None else out.details), "arm_reset": float(arm_reset)},
        )
        return result, after
