"""The Soft ScoopGripper's scoop grasp (thesis ch. 3.2.3): its executor over the Arm,
ScoopHand and DepthCamera interfaces.
"""

from __future__ import annotations

import contextlib
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any, Literal

import numpy as np
import trimesh

from scoopcell.behaviors.grippers.ssg_moves import release_tipping, retreat_open
from scoopcell.devices.errors import MotionRejected
from scoopcell.devices.interfaces import Arm, DepthCamera, ScoopHand
from scoopcell.planners.genetic import GASettings
from scoopcell.planners.grippers.ssg import SoftScoopGripperGeometry
from scoopcell.planners.objects import GraspObject
from scoopcell.planners.scoop_grasp.plan import (
    BenchBounds,
    ScoopGraspPlan,
    SeenClearance,
    plan_on_bench,
    plan_scoop_grasp,
)
from scoopcell.planners.scoop_grasp.poses import (
    ScoopGraspPoses,
    T_world_object,
    grasp_poses,
    object_in_plane,
    sliding_frame,
)
from scoopcell.vision.free_space import DepthView
from scoopcell.vision.point_cloud import crop_box, depth_to_points
from scoopcell.vision.scene_segmentation import Scene, choose_plane, complete_on_planes, segment_scene

EventSink = Callable[[str, dict[str, Any]], None]


PlaneName = Literal["table", "wall", "auto"]


@dataclass(frozen=True)
class ScoopGraspSettings:
    """Execution parameters (m, N, rad, s). ``workspace_lo_m``/``hi_m`` crop the cloud to the
    bench; ``arm_base_xy_m`` orients the table slide (away from the base)."""

    plane: PlaneName = "table"
    objective: Literal["f_o1", "f_o2"] = "f_o2"
    seed: int = 0
    workspace_lo_m: tuple[float, float, float] = (0.3, -0.27, -0.02)
    workspace_hi_m: tuple[float, float, float] = (0.85, 0.27, 0.30)  # clear of the tote
    min_plane_extent_m: float = 0.2  # a bowl's rim (16 cm) is not a plane of the scene
    support_gap_m: float = 0.08  # a bowl seen from above shows its rim only, 5 cm up
    arm_base_xy_m: tuple[float, float] = (0.0, 0.0)
    bounds: BenchBounds = field(default_factory=BenchBounds)
    ga: GASettings = field(default_factory=GASettings)
    approach_height_m: float = 0.05
    contact_force_n: float = 3.0
    slide_force_n: float = 25.0
    slide_speed_m_s: float = 0.05
    # The slide and the tuck end where the force against their travel rises this much above
    # its start (N): the fingers landed on the object, or the wedge jammed on one pinned at a
    # wall. Pressing on, the stiff arm crushes it (a bowl's rim into the table at 440 N).
    slide_stop_n: float | None = 50.0
    tuck_stop_n: float | None = 25.0
    attack_rad: float = math.radians(8.0)  # tip down: the wedge leads and presses into the mat
    clearance_m: float = 0.02
    overtravel_m: float = 0.08  # the object is pushed ahead as the wedge gets under it
    wall_overtravel_m: float = 0.02  # down a wall the object stands on the table: it is not pushed
    unload_m: float = 0.003
    flex_effort: float = 1.0
    tuck_m: float = 0.03  # after the fingers close, slide on this much further: they hold it back
    cage_effort: float = 1.0
    close_scoop: bool = True
    slender_ratio: float = 1.5  # taller than this times its narrowest width: the scoop stays open
    curl_for_tall: bool = True  # on the table, objects taller than the fingers: slide with them curled
    back_off_m: float = 0.02  # against the slide before the lift (an object pinned by the scoop drags)
    lift_clear_m: float = 0.01  # off the plane with the back-off (see ``_do_lift``)
    lift_m: float = 0.15
    carry_speed_scale: float = 0.5  # of the joint limits, where the straight carry is not possible
    carry_speed_m_s: float = 0.1
    carry_retreat_m: float = 0.1
    release_tilt_rad: float = math.radians(40.0)
    dropoff_pose: np.ndarray | None = None  # T_world_tcp the hand carries the object to
    min_object_points: int = 60


@dataclass
class ScoopGraspReport:
    """How a grasp went: the final state, the state where it failed and why, the plan, the
    plane used, the states visited with their outcomes, and the time taken (cell clock, s)."""

    outcome: str = "failed"
    failed_in: str | None = None
    reason: str | None = None
    plane: str | None = None
    plan: ScoopGraspPlan | None = None
    trace: list[tuple[str, str]] = field(default_factory=list)
    held_at_dropoff: bool | None = None
    duration_s: float = 0.0


class ScoopGrasp:
    """The states of one scoop grasp with an arm (with wrist force sensing), the SSG and a
    fixed RGB-D camera, as handlers (``handlers()``) the state runner calls: the grasp runs
    nested in the cell machine (``behaviors.scoop_grasp.order``: ``run_single_grasp`` for one,
    ``ScoopGraspOrder`` for an order). ``held`` (optional) says whether the object is still in the hand at the drop-off
    — the palm-less SSG has no in-hand sensor, so a caller that knows (the simulation's
    judge, an operator) may answer; without it the report leaves it unknown."""

    def __init__(
        self,
        arm: Arm,
        hand: ScoopHand,
        camera: DepthCamera,
        geometry: SoftScoopGripperGeometry,
        settings: ScoopGraspSettings,
        on_event: EventSink | None = None,
        held: Callable[[], bool] | None = None,
        clock: Callable[[], float] = time.monotonic,
        object_name: str = "object",
    ) -> None:
        self.arm, self.hand, self.camera = arm, hand, camera
        self.g = geometry
        self.s = settings
        self._emit = on_event or (lambda name, data: None)
        self._held = held
        self._clock = clock
        self._name = object_name
        self.report = ScoopGraspReport()
        self._scene: Scene | None = None
        self._view: DepthView | None = None
        self._plane_index: int | None = None
        self._poses: ScoopGraspPoses | None = None
        self._tall = False
        self._slender = False

    def handlers(self) -> dict[str, Callable[[], tuple[str, str | None]]]:
        """Each state's handler: it returns the outcome and, when not ``succeeded``, why."""
        return {
            "perceive": self._do_perceive,
            "plan": self._do_plan,
            "set_fingers": self._do_set_fingers,
            "orient": self._do_orient,
            "approach": self._do_approach,
            "slide": self._do_slide,
            "flex": self._do_flex,
            "cage": self._do_cage,
            "lift": self._do_lift,
            "carry": self._do_carry,
            "release": self._do_release,
            "retreat": self._do_retreat,
        }

    # -- states ---------------------------------------------------------------------------
    def _do_perceive(self) -> tuple[str, str | None]:
        frame = self.camera.read_rgbd()
        self._view = DepthView(frame.depth_m, frame.intrinsics.matrix(), frame.T_world_camera)
        pts = depth_to_points(frame.depth_m, frame.intrinsics.matrix(), frame.T_world_camera)
        pts = crop_box(pts, np.asarray(self.s.workspace_lo_m), np.asarray(self.s.workspace_hi_m))
        try:
            scene = segment_scene(
                pts,
                seed=self.s.seed,
                touch_m=0.012,
                min_plane_extent_m=self.s.min_plane_extent_m,
                support_gap_m=self.s.support_gap_m,
            )
        except ValueError as e:
            return "failed", str(e)
        if len(scene.object_points) < self.s.min_object_points:
            return "failed", f"the object cluster has {len(scene.object_points)} points"
        self._scene = complete_on_planes(scene)
        if self.s.plane == "auto":
            idx, scores = choose_plane(self._scene, "auto", score=self._plan_score)
        else:
            try:
                idx, scores = choose_plane(self._scene, self.s.plane)
            except ValueError as e:
                return "failed", str(e)
        self._plane_index = idx
        self.report.plane = self._scene.planes[idx].kind
        self._emit("scene", {"planes": len(scene.planes), "plane": self.report.plane, "scores": scores})
        return "succeeded", None

    def _plan_score(self, local_mesh: trimesh.Trimesh) -> float:
        """The f_o2 (or configured) fitness of the hull in a candidate plane's frame."""
        obj = GraspObject(self._name, 0.0, (), local_mesh)
        return plan_scoop_grasp(
            obj, self.s.objective, seed=self.s.seed, geometry=self.g, settings=self.s.ga
        ).fitness

    def _do_plan(self) -> tuple[str, str | None]:
        assert self._scene is not None and self._plane_index is not None
        plane = self._scene.planes[self._plane_index]
        hull = self._scene.object_mesh
        at_wall = False
        if plane.kind == "wall":
            hint = np.array([0.0, 0.0, -1.0])
        else:
            c = np.asarray(hull.centroid)
            hint = np.r_[c[:2] - np.asarray(self.s.arm_base_xy_m), 0.0]
            walls = [
                self._scene.planes[i] for i in self._scene.touched if self._scene.planes[i].kind == "wall"
            ]
            if walls:  # straight at the wall it leans on: the wall holds it while the wedge gets under
                hint, at_wall = -walls[0].normal, True
        T_wp = sliding_frame(plane.normal, plane.offset_m, hull, hint)
        obj = object_in_plane(self._name, hull, T_wp)
        plan = plan_on_bench(
            obj,
            self.s.objective,
            plane.kind,
            at_wall,
            self.s.seed,
            self.g,
            self.s.bounds,
            self.s.ga,
            self._seen_clearance(T_world_object(hull, T_wp)),
        )
        self.report.plan = plan
        if plan.fitness <= 0.0:
            return "failed", "no feasible pre-grasp pose"
        height = float(obj.mesh.bounds[1][2])
        # On a wall the curled fingers did worse (10/99 against 19/99 straight): table only.
        self._tall = self.s.curl_for_tall and plane.kind == "table" and self._taller_than_fingers(height)
        width = float(np.min(obj.mesh.extents[:2]))
        self._slender = plane.kind == "table" and height > self.s.slender_ratio * width
        others = tuple(
            (p.normal, p.offset_m) for i, p in enumerate(self._scene.planes) if i != self._plane_index
        )
        self._poses = grasp_poses(
            plan.x,
            obj,
            T_wp,
            self.g,
            self._attack_rad(height),
            self.s.clearance_m,
            self.s.wall_overtravel_m if plane.kind == "wall" else self.s.overtravel_m,
            self.s.approach_height_m,
            stop_planes=others,
        )
        self._emit("plan", {"x": plan.x, "fitness": plan.fitness, "time_s": plan.time_s})
        return "succeeded", None

    def _seen_clearance(self, T_world_obj: np.ndarray) -> SeenClearance | None:
        """``DepthView.clearance_m`` of the perceived frame, for object-frame points."""
        view = self._view
        if view is None:
            return None
        R, t = T_world_obj[:3, :3], T_world_obj[:3, 3]
        return lambda pts_O: view.clearance_m(pts_O @ R.T + t)

    def _taller_than_fingers(self, height_m: float) -> bool:
        g = self.g
        return height_m + 0.003 > g.palm_height_m - g.finger_width_m / 2

    def _attack_rad(self, height_m: float) -> float:
        """The tip-down pitch, less where it would lower the extended fingertips onto an
        object of ``height_m`` (3 mm to spare)."""
        g = self.g
        reach = g.finger_length_m - g.scoop_length_m / 2  # fingertips ahead of the hand's origin
        room = g.palm_height_m - g.finger_width_m / 2 - height_m - 0.003
        if room <= 0.0:
            return 0.0  # taller than the fingers: they will meet it whatever the pitch
        return float(min(self.s.attack_rad, math.asin(min(room / reach, 1.0))))

    def _do_set_fingers(self) -> tuple[str, str | None]:
        """Scoop flat, fingers straight and flat (dovetails at 0: a turned square phalanx
        reaches lower and would catch tall objects during the slide)."""
        self.hand.open_scoop()
        self.hand.extend_fingers()
        self.hand.set_dovetails(0.0, 0.0)
        if self._tall:  # curled up against the palm: they would push a tall object away
            self.hand.flex_fingers(self.s.flex_effort)
        return "succeeded", None

    def _do_orient(self) -> tuple[str, str | None]:
        """A joint move to 15 cm above the approach pose (clear of the table and the object),
        then straight down to it."""
        assert self._poses is not None
        for rise_m in (0.15, 0.08, 0.0):  # the highest waypoint the arm reaches
            above = self._poses.T_approach.copy()
            above[2, 3] += rise_m
            try:
                r = self.arm.move_to_pose(above)
                if rise_m > 0.0 and r.status == "done":
                    r = self.arm.move_linear(self._poses.T_approach, 0.15)
                break
            except MotionRejected as e:
                if rise_m == 0.0:
                    return "failed", f"{type(e).__name__}: {e}"
        return ("succeeded", None) if r.status == "done" else ("failed", f"move ended {r.status}")

    def _do_approach(self) -> tuple[str, str | None]:
        """Guarded move along the plane's normal until the wrist feels the surface. Where the
        straight line from the approach pose is beyond the arm's limits (near a singularity),
        a short joint move to 1 cm above the start goes first."""
        assert self._poses is not None
        n = self._poses.normal_world
        T = self._poses.T_slide_start.copy()
        T[:3, 3] -= 0.02 * n  # 2 cm into the plane: contact comes first
        try:
            r = self.arm.guarded_move_linear(T, self.s.contact_force_n, 0.02)
        except MotionRejected:
            hover = self._poses.T_slide_start.copy()
            hover[:3, 3] += 0.01 * n
            self.arm.move_to_pose(hover, 0.3)
            r = self.arm.guarded_move_linear(T, self.s.contact_force_n, 0.02)
        return (
            ("succeeded", None)
            if r.status == "contact"
            else ("failed", f"no contact with the plane ({r.status})")
        )

    def _do_slide(self) -> tuple[str, str | None]:
        assert self._poses is not None
        r = self.arm.force_move_linear(
            self._poses.T_slide_end,
            -self._poses.normal_world,
            self.s.slide_force_n,
            self.s.slide_speed_m_s,
            stop_force_n=self.s.slide_stop_n,
        )
        # Stopped by resistance, or where the line leaves the arm's joints (``blocked``), the
        # wedge is as far under as it goes: the fingers close there.
        return (
            ("succeeded", None)
            if r.status in ("done", "contact", "blocked")
            else ("failed", f"slide ended {r.status}")
        )

    def _do_flex(self) -> tuple[str, str | None]:
        assert self._poses is not None
        T = self.arm.tcp_pose()
        T[:3, 3] += self.s.unload_m * self._poses.normal_world  # stop pressing before closing
        with contextlib.suppress(MotionRejected):  # a 3 mm line can be near-singular: then press on
            self.arm.move_linear(T, 0.02)
        assert self.report.plan is not None
        if self._tall:
            return "succeeded", None  # already curled: the object leans on them and the palm
        x = self.report.plan.x
        self.hand.set_dovetails(x["theta_r_rad"], x["theta_l_rad"])  # θR*, θL*
        self.hand.flex_fingers(self.s.flex_effort)
        return "succeeded", None

    def _do_cage(self) -> tuple[str, str | None]:
        """Optionally tuck the scoop further under (the flexed fingers hold the object back),
        then close the scoop toward the fingers — except under a slender object standing on
        the table (a chips can): tilted by the closing scoop, it topples over the palm; it is
        lifted standing on the open scoop between palm and curled fingers."""
        assert self._poses is not None
        if self.s.tuck_m > 0.0:
            T = self.arm.tcp_pose()
            u = (
                self._poses.T_slide_end[:3, 0]
                - (self._poses.T_slide_end[:3, 0] @ self._poses.normal_world) * self._poses.normal_world
            )
            T[:3, 3] += self.s.tuck_m * u / np.linalg.norm(u)
            with contextlib.suppress(MotionRejected):
                self.arm.force_move_linear(
                    T,
                    -self._poses.normal_world,
                    self.s.slide_force_n,
                    self.s.slide_speed_m_s / 2,
                    stop_force_n=self.s.tuck_stop_n,
                )
        if self.s.close_scoop and not self._slender:
            self.hand.close_scoop(self.s.cage_effort)
        return "succeeded", None

    def _do_lift(self) -> tuple[str, str | None]:
        """Back off against the slide, then straight up: an object the scoop pushed against a
        wall, lifted there, drags on the wall and is pulled out of the hand. Not far: an object
        that leans on the wall stays there while the scoop backs out from under it (the table
        toward a wall, seeds 3302 / 9302: 66 / 70 of 99 carried with 5 cm, 71 / 71 with 3 cm,
        73 / 72 with 2 cm). With the back-off the hand leaves the plane by ``lift_clear_m``:
        down a wall the scoop holds the object pressed on the wall's face, which drags it
        out of the fingers as it rises (the thesis's Exp. 2, seed 3302: 46 → 50 of 99 held
        down the wall with 1 cm instead of 2 mm, 48 with 2 cm; seed 9302: 45 and 45; the
        table toward the wall 67 → 70)."""
        assert self._poses is not None
        n = self._poses.normal_world
        u = self._poses.T_slide_end[:3, 0] - (self._poses.T_slide_end[:3, 0] @ n) * n
        back_m = self.s.back_off_m
        if back_m > 0.0 and np.linalg.norm(u) > 1e-6:
            T = self.arm.tcp_pose()
            T[:3, 3] += self.s.lift_clear_m * n - back_m * u / np.linalg.norm(u)
            try:
                self.arm.move_linear(T, 0.02)
            except MotionRejected:  # near the arm's reach the line is refused: the same few cm in joint space
                with contextlib.suppress(MotionRejected):
                    self.arm.move_to_pose(T, 0.05)
        T = self.arm.tcp_pose()
        T[2, 3] += self.s.lift_m
        try:
            r = self.arm.move_linear(T, 0.1)
        except MotionRejected:  # the line passes near a singularity: the same lift in joint space, slowly
            r = self.arm.move_to_pose(T, 0.1)
        return ("succeeded", None) if r.status == "done" else ("failed", f"lift ended {r.status}")

    def _do_carry(self) -> tuple[str, str | None]:
        """To the drop-off in a straight line with the hand's orientation turned only about
        the vertical (a joint move swings the hand and throws tall objects off); a joint move
        at low speed where the line is beyond the arm."""
        if self.s.dropoff_pose is not None:
            T = self.arm.tcp_pose()
            # First straight back toward the arm's base, clear of a wall the hand may be at.
            back = np.r_[np.asarray(self.s.arm_base_xy_m) - T[:2, 3], 0.0]
            if np.linalg.norm(back) > 1e-6 and self.s.carry_retreat_m > 0.0:
                W = T.copy()
                W[:3, 3] += self.s.carry_retreat_m * back / np.linalg.norm(back)
                with contextlib.suppress(MotionRejected):
                    self.arm.move_linear(W, self.s.carry_speed_m_s)
            goal = self.s.dropoff_pose.copy()
            try:
                r = self.arm.move_linear(goal, self.s.carry_speed_m_s)
            except MotionRejected:
                r = self.arm.move_to_pose(goal, min(self.s.carry_speed_scale, 0.3))
            if r.status != "done":
                return "failed", f"carry ended {r.status} at {np.round(T[:3, 3], 3).tolist()}"
        if self._held is not None:
            self.report.held_at_dropoff = bool(self._held())
            if not self.report.held_at_dropoff:
                return "failed", "the object is not in the hand at the drop-off"
        return "succeeded", None

    def _do_release(self) -> tuple[str, str | None]:
        """Open the scoop, straighten the fingers and tip the scoop down so the object slides off."""
        release_tipping(self.arm, self.hand, self.s.release_tilt_rad)
        return "succeeded", None

    def _do_retreat(self) -> tuple[str, str | None]:
        retreat_open(self.arm, self.hand)
        return "succeeded", None
