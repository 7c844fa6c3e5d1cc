"""The grasp with learned primitives (thesis ch. 4.3.1) over the Arm, ScoopHand and DepthCamera
interfaces: the object's cloud from the fixed RGB-D camera gives its frame {O} and box; a
``GraspChooser`` (the learned primitives, or a synthetic demonstrator) gives the pre-grasp, the
dovetails and the approach path; the arm follows the path, the fingers flex until they touch,
the scoop closes, the hand lifts and turns the scoop level against gravity and carries the
object to the drop-off. A path that ends sliding on the table first sets the scoop's tip down
short of the object (``behaviors.primitives.lineup``): the learned path's last leg descends
diagonally, and followed as it is the scoop lands on the object instead of sliding under it.

An object standing taller than the extended fingers' underside, under a scoop slid in nearly
flat, is grasped as the ch. 3 scoop grasp does it (``behaviors.scoop_grasp.executor``): the
fingers curl against the palm before the approach (straight, their tips meet its side and push
it over), the slide goes on a few cm past the path's end until the object stands on the scoop
against them, a slender one is not squeezed by the closing scoop (it would topple it over the
palm), and the lift first turns the scoop level and a little past it, tip up, about its back
edge, so the object leans back on palm and fingers instead of sliding off the tip."""

from __future__ import annotations

import contextlib
import dataclasses
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.behaviors.grippers.ssg_moves import release_tipping, retreat_open
from scoopcell.behaviors.primitives.lineup import along_m, lineup_pose
from scoopcell.devices.errors import MotionRejected
from scoopcell.devices.interfaces import Arm, DepthCamera, MoveResult, RgbdFrame, ScoopHand
from scoopcell.planners.primitives.choice import GraspChoice, GraspChooser, NoPrimitive
from scoopcell.planners.primitives.object_model import ObjectFrame, object_frame
from scoopcell.vision.point_cloud import crop_box, depth_to_points
from scoopcell.vision.scene_segmentation import segment_scene

EventSink = Callable[[str, dict[str, Any]], None]


@dataclass(frozen=True)
class PrimitiveGraspSettings:
    """Execution parameters (m, m/s, rad, s). ``workspace_lo_m``/``hi_m`` crop the cloud to
    the table in front of the arm; ``arm_base_xy_m`` fixes the sign of the object frame;
    ``primitive_index`` picks a primitive of the object's class (None: the chooser's pick)."""

    seed: int = 0
    workspace_lo_m: tuple[float, float, float] = (0.3, -0.27, -0.02)
    workspace_hi_m: tuple[float, float, float] = (0.85, 0.27, 0.35)
    min_plane_extent_m: float = 0.2
    support_gap_m: float = 0.08
    min_object_points: int = 40
    arm_base_xy_m: tuple[float, float] = (0.0, 0.0)
    primitive_index: int | None = None
    approach_speed_m_s: float = 0.1
    scoop_length_m: float = 0.101  # where the scoop's tip is: H's origin is the scoop's centre
    scoop_width_m: float = 0.070
    table_tip_height_m: float = 0.01  # a pre-grasp with the tip this low slides on the table
    slide_force_n: float = 25.0  # pressing the table on that last leg, as a user's hand would
    slide_speed_m_s: float = 0.05
    unload_m: float = 0.003  # up after the slide, before the fingers close
    path_waypoints: int = 6  # of the chosen path, the last ones followed in straight lines
    flex_effort: float = 1.0
    scoop_effort: float = 1.0
    lift_m: float = 0.15
    lift_speed_m_s: float = 0.08
    carry_speed_m_s: float = 0.1
    release_tilt_rad: float = math.radians(40.0)
    dropoff_pose: np.ndarray | None = None  # T_world_tcp the hand carries the object to
    finger_underside_m: float = 0.085  # the extended fingers' underside above the scoop (the hand's spec)
    tall_margin_m: float = 0.003  # an object within this of the fingers' underside counts as tall
    # the tall-object grasp is for a scoop slid under the object, pitched less than this tip
    # down; a steeper one only props its foot (seven training objects, 4 users × 2 directions:
    # strategy A held 2/56 with the tall grasp, 6/56 without; strategy B 45/56 against 23/56)
    slid_under_max_pitch_rad: float = math.radians(20.0)
    slender_ratio: float = 1.5  # standing taller than this × its narrow side: the scoop stays open
    tall_tilt_back_rad: float = math.radians(10.0)  # past level, tip up, under a tall object
    tilt_speed_scale: float = 0.1  # of the joints' speed limits, turning back under a tall object
    tall_overtravel_m: float = 0.04  # the slide on past the pre-grasp under a tall object
    slide_stop_n: float = 50.0  # the slide ends where the force against it rises this much
    # a slide begins with the scoop's tip set down this far short of the object's nearest point
    # in the scoop's lane (the scoop's width and lineup_lane_margin_m each side), this high
    # above the pre-grasp (the slide presses it down to the table): ``behaviors.primitives.lineup``
    lineup_clear_m: float = 0.015
    lineup_lane_margin_m: float = 0.01
    lineup_above_m: float = 0.005


@dataclass
class PrimitiveGraspReport:
    """How a grasp went: the final state, where it failed and why, the chosen grasp, the
    object's frame and box and cloud, the states visited, whether the object was in the hand at the
    drop-off, the time taken (cell clock, s)."""

    outcome: str = "failed"
    failed_in: str | None = None
    reason: str | None = None
    choice: GraspChoice | None = None
    frame: ObjectFrame | None = None
    cloud_world_m: np.ndarray | None = None  # the object's points the camera saw (world, m)
    trace: list[tuple[str, str]] = field(default_factory=list)
    held_at_dropoff: bool | None = None
    duration_s: float = 0.0


def perceive_object(frame: RgbdFrame, s: PrimitiveGraspSettings) -> np.ndarray:
    """The object's points (world, m) in an RGB-D frame: the cloud cropped to the workspace,
    the table's plane taken out (RANSAC), the largest cluster on it. ValueError when there is
    no table or too few points."""
    pts = depth_to_points(frame.depth_m, frame.intrinsics.matrix(), frame.T_world_camera)
    pts = crop_box(pts, np.asarray(s.workspace_lo_m), np.asarray(s.workspace_hi_m))
    scene = segment_scene(
        pts,
        seed=s.seed,
        touch_m=0.012,
        min_plane_extent_m=s.min_plane_extent_m,
        support_gap_m=s.support_gap_m,
    )
    if len(scene.object_points) < s.min_object_points:
        raise ValueError(f"the object cluster has {len(scene.object_points)} points")
    return np.asarray(scene.object_points)


def level_pose(T_world_hand: np.ndarray) -> np.ndarray:
    """The same position with the scoop perpendicular to gravity: H's z up, its x the
    horizontal part of the present x (the heading kept); for a hand rolled on its side
    (x nearly vertical) the heading of its z is kept instead."""
    R = np.asarray(T_world_hand)[:3, :3]
    heading = R[:2, 0] if np.linalg.norm(R[:2, 0]) > 0.2 else R[:2, 2]
    yaw = math.atan2(float(heading[1]), float(heading[0]))
    T = np.array(T_world_hand, dtype=float)
    T[:3, :3] = Rotation.from_euler("z", yaw).as_matrix()
    return T


class PrimitiveGrasp:
    """The states of one grasp with a learned primitive, as handlers the state runner calls
    (``behaviors.primitives.order`` runs them nested in the cell machine). ``held`` (optional)
    says whether the object is in the hand at the drop-off (the SSG has no in-hand sensor)."""

    def __init__(
        self,
        arm: Arm,
        hand: ScoopHand,
        camera: DepthCamera,
        chooser: GraspChooser,
        settings: PrimitiveGraspSettings,
        on_event: EventSink | None = None,
        held: Callable[[], bool] | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.arm, self.hand, self.camera = arm, hand, camera
        self.chooser = chooser
        self.s = settings
        self._emit = on_event or (lambda name, data: None)
        self._held = held
        self._clock = clock
        self.report = PrimitiveGraspReport()
        self.object_points: np.ndarray | None = None
        self._tall = False  # slid under from the table and taller than the fingers' underside
        self._slender = False  # tall, and taller than slender_ratio × its narrow side

    def handlers(self) -> dict[str, Callable[[], tuple[str, str | None]]]:
        """Each state's handler: it returns the outcome and, when not ``succeeded``, why."""
        return {
            "perceive": self._do_perceive,
            "choose": self._do_choose,
            "set_fingers": self._do_set_fingers,
            "approach": self._do_approach,
            "flex": self._do_flex,
            "close_scoop": self._do_close_scoop,
            "lift": self._do_lift,
            "level": self._do_level,
            "carry": self._do_carry,
            "release": self._do_release,
            "retreat": self._do_retreat,
        }

    def _do_perceive(self) -> tuple[str, str | None]:
        try:
            self.object_points = perceive_object(self.camera.read_rgbd(), self.s)
        except ValueError as e:
            return "failed", str(e)
        self.report.cloud_world_m = self.object_points
        self.report.frame = object_frame(self.object_points, self.s.arm_base_xy_m)
        self._emit("object", {"lwh_m": np.round(self.report.frame.lwh_m, 4).tolist()})
        return "succeeded", None

    def _do_choose(self) -> tuple[str, str | None]:
        assert self.report.frame is not None and self.object_points is not None
        try:
            choice = self.chooser.choose(self.report.frame, self.object_points, self.s.primitive_index)
        except NoPrimitive as e:
            return "failed", str(e)
        self.report.choice = choice
        l_m, w_m, h_m = (float(v) for v in self.report.frame.lwh_m)
        T_pre = choice.T_world_pregrasp
        slid_under = self._on_table(T_pre) and -T_pre[2, 0] < math.sin(self.s.slid_under_max_pitch_rad)
        self._tall = slid_under and h_m + self.s.tall_margin_m > self.s.finger_underside_m
        self._slender = self._tall and h_m > self.s.slender_ratio * min(l_m, w_m)
        self._emit(
            "primitive",
            {
                "class": choice.object_class,
                "primitive": choice.primitive,
                "strategy": choice.strategy,
                "pregrasp_m": np.round(choice.T_world_pregrasp[:3, 3], 4).tolist(),
                "tall": self._tall,
                "slender": self._slender,
            },
        )
        return "succeeded", None

    def _do_set_fingers(self) -> tuple[str, str | None]:
        """Scoop open, fingers straight on the chosen dovetails; curled against the palm for a
        tall object (their tips would push it over)."""
        assert self.report.choice is not None
        self.hand.open_scoop()
        self.hand.extend_fingers()
        self.hand.set_dovetails(*self.report.choice.dovetails_rad)
        if self._tall:
            self.hand.flex_fingers(self.s.flex_effort)
        return "succeeded", None

    def _on_table(self, T_world_hand: np.ndarray) -> bool:
        """Whether the pre-grasp puts the scoop's tip on the table (not rolled on its side)."""
        tip = T_world_hand[:3, :3] @ np.array([self.s.scoop_length_m / 2, 0.0, 0.0]) + T_world_hand[:3, 3]
        return bool(tip[2] < self.s.table_tip_height_m and T_world_hand[2, 2] > 0.5)

    def _to_start(self, T_start: np.ndarray) -> MoveResult:
        """To the path's first pose: a joint move to above it (the highest of 15, 8, 0 cm the
        arm reaches: a joint move swings the hand, low it would sweep the fingers through the
        table or the tote), then straight down to it."""
        for rise_m in (0.15, 0.08, 0.0):
            above = np.array(T_start, dtype=float)
            above[2, 3] += rise_m
            try:
                r = self.arm.move_to_pose(above)
            except MotionRejected:
                if rise_m == 0.0:
                    raise
                continue
            if rise_m > 0.0 and r.status == "done":
                r = self.arm.move_linear(T_start, self.s.approach_speed_m_s)
            return r
        raise AssertionError("unreachable")

    def _to_first_reachable(self, poses: list[np.ndarray]) -> tuple[MoveResult, list[np.ndarray]]:
        """To the first of ``poses`` (all but the last) the arm reaches (``_to_start``): a
        path learned elsewhere may begin where this arm cannot be (behind its own base, say);
        the poses still ahead. MotionRejected when none is reachable."""
        for i, T in enumerate(poses[:-1]):
            try:
                return self._to_start(T), poses[i + 1 :]
            except MotionRejected:
                if i == len(poses) - 2:
                    raise
        return self._to_start(poses[-1]), []

    def _do_approach(self) -> tuple[str, str | None]:
        """To the path's first reachable kept waypoint, then straight lines through the rest
        (a joint move where a line is refused: a user's reach is no straight line either). A
        last leg that ends with the scoop's tip on the table is a slide pressing the table
        (``slide_force_n``: the wedge gets under the object only if pressed down), then the
        hand is unloaded by ``unload_m``."""
        assert self.report.choice is not None
        path = self.report.choice.path_world
        keep = np.unique(np.round(np.linspace(0, len(path) - 1, self.s.path_waypoints)).astype(int))
        poses = [path[i] for i in keep]
        slide = self._on_table(path[-1])
        if slide:
            poses = self._lined_up(poses)
        try:
            r, rest = self._to_first_reachable(poses)
            if rest:
                self._emit("path_started", {})  # the reach proper begins here
            for k, T in enumerate(rest):
                if r.status != "done":
                    break
                if slide and k == len(rest) - 1:
                    r = self._slide_to(T)
                    continue
                try:
                    r = self.arm.move_linear(T, self.s.approach_speed_m_s)
                except MotionRejected:
                    r = self.arm.move_to_pose(T, 0.3)
        except MotionRejected as e:
            return "failed", f"the approach path: {e}"
        if r.status != "done":
            return "failed", f"the approach ended {r.status}"
        if slide:
            T = self.arm.tcp_pose()
            T[2, 3] += self.s.unload_m
            with contextlib.suppress(MotionRejected):
                self.arm.move_linear(T, 0.02)
        return "succeeded", None

    def _lined_up(self, poses: list[np.ndarray]) -> list[np.ndarray]:
        """The approach's poses, ending in a slide, with the scoop first set down on the table
        short of the object (``lineup_pose``; the waypoints at or ahead of it dropped): the
        slide then meets the object with the wedge."""
        assert self.object_points is not None
        T_pre = poses[-1]
        L = lineup_pose(
            T_pre,
            self.object_points,
            self.s.scoop_length_m,
            self.s.scoop_width_m / 2 + self.s.lineup_lane_margin_m,
            self.s.lineup_clear_m,
        )
        if L is None:
            return poses
        L[2, 3] += self.s.lineup_above_m
        self._emit("lineup", {"back_m": round(-along_m(L, T_pre), 4)})
        return [*(T for T in poses[:-1] if along_m(T, L) < 0.0), L, T_pre]

    def _slide_to(self, T_world_hand: np.ndarray) -> MoveResult:
        """The last leg on the table, pressing it, ended where the resistance rises by
        ``slide_stop_n`` (fingers or palm met the object: on, it is crushed) or where the line
        leaves the arm's joints — as far as it goes, ``done`` either way. Under a tall object a
        slide that reached the path's end (``path_end`` is emitted there) goes on by
        ``tall_overtravel_m`` along the leg's heading: a standing object is pushed ahead of the
        wedge until it stands on the scoop against the curled fingers."""
        T = np.array(T_world_hand, dtype=float)
        heading = T[:3, 3] - self.arm.tcp_pose()[:3, 3]
        heading[2] = 0.0
        r = self._press_to(T)
        on = self._tall and self.s.tall_overtravel_m > 0.0 and np.linalg.norm(heading) > 1e-6
        if on and r.status == "done":
            self._emit("path_end", {})
            T[:3, 3] += self.s.tall_overtravel_m * heading / np.linalg.norm(heading)
            r = self._press_to(T)
        return dataclasses.replace(r, status="done") if r.status in ("contact", "blocked") else r

    def _press_to(self, T_world_hand: np.ndarray) -> MoveResult:
        """A force move to ``T_world_hand`` pressing the table with ``slide_force_n``, stopped
        by ``slide_stop_n`` of resistance (``contact``)."""
        return self.arm.force_move_linear(
            T_world_hand,
            np.array([0.0, 0.0, -1.0]),
            self.s.slide_force_n,
            self.s.slide_speed_m_s,
            stop_force_n=self.s.slide_stop_n,
        )

    def _do_flex(self) -> tuple[str, str | None]:
        if not self._tall:  # a tall object's fingers are already curled: it leans on them
            self.hand.flex_fingers(self.s.flex_effort)
        return "succeeded", None

    def _do_close_scoop(self) -> tuple[str, str | None]:
        if not self._slender:  # under a slender standing object the closing scoop topples it
            self.hand.close_scoop(self.s.scoop_effort)
        return "succeeded", None

    def _carry_pose(self, T_world_hand: np.ndarray) -> np.ndarray:
        """The pose the object is carried in at this position: the scoop level
        (``level_pose``), tipped back by ``tall_tilt_back_rad`` under a tall object."""
        T = level_pose(T_world_hand)
        if self._tall:
            T[:3, :3] = T[:3, :3] @ Rotation.from_euler("y", -self.s.tall_tilt_back_rad).as_matrix()
        return T

    def _tilt_back(self) -> None:
        """Under a tall object, before it leaves the table: the scoop turned to its carry pose
        about its back edge (the tip rises, the back edge stays), 5 mm up — a slow joint move
        (``tilt_speed_scale``), not a straight line: the two end a few millimetres apart, but
        a tall object standing near the tip fell more often with the line (tall objects slid
        under, Table 4.4's placements: held 73/118 and 72/112 on two seeds with the line,
        83/118 and 83/112 with the joint move)."""
        T = self.arm.tcp_pose()
        half = np.array([self.s.scoop_length_m / 2, 0.0, 0.0])
        back_edge = T[:3, 3] - T[:3, :3] @ half
        G = self._carry_pose(T)
        G[:3, 3] = back_edge + G[:3, :3] @ half + np.array([0.0, 0.0, 0.005])
        with contextlib.suppress(MotionRejected):
            self.arm.move_to_pose(G, self.s.tilt_speed_scale)

    def _do_lift(self) -> tuple[str, str | None]:
        if self._tall:
            self._tilt_back()
        T = self.arm.tcp_pose()
        T[2, 3] += self.s.lift_m
        try:
            r = self.arm.move_linear(T, self.s.lift_speed_m_s)
        except MotionRejected:  # near a singularity the line is refused: the same lift in joint space
            r = self.arm.move_to_pose(T, 0.2)
        return ("succeeded", None) if r.status == "done" else ("failed", f"the lift ended {r.status}")

    def _do_level(self) -> tuple[str, str | None]:
        """The scoop turned to its carry pose (``_carry_pose``; a joint move: a pure rotation)."""
        r = self.arm.move_to_pose(self._carry_pose(self.arm.tcp_pose()), 0.3)
        return ("succeeded", None) if r.status == "done" else ("failed", f"levelling ended {r.status}")

    def _do_carry(self) -> tuple[str, str | None]:
        """To above the drop-off in a straight line in the carry pose (``_carry_pose``; a slow
        joint move where the line is beyond the arm); then the judge, where there is one."""
        if self.s.dropoff_pose is not None:
            goal = self._carry_pose(self.arm.tcp_pose())  # the heading kept: the object is not swung
            goal[:3, 3] = np.asarray(self.s.dropoff_pose)[:3, 3]
            try:
                r = self.arm.move_linear(goal, self.s.carry_speed_m_s)
            except MotionRejected:
                r = self.arm.move_to_pose(goal, 0.3)
            if r.status != "done":
                return "failed", f"the carry ended {r.status}"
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
