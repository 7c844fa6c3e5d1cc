"""The Soft ScoopGripper's decluttering primitives (thesis ch. 5.2.2) over the Arm and
ScoopHand interfaces.

Grasp at the action's point (on the object to take) with heading β, by the rules of
``planners.declutter.ssg_rules``: the scoop's tip goes down on the free table just past the
object's edge behind the point, as the heightmap shows it (``grasp_tip``); the inclination α is
15° under a low object and 45° under a taller one when that scoop comes down clear of what lies
behind, else steep; the fingers' dovetails start turned inward on an object narrower than their
span and turn away from clutter by the hand mask. Then a straight descent that stops when the
wrist feels the table or an object; a tilted scoop slides its tip along the table to just behind
the point (a 15° one pressing 25 N, as the ch. 3 slide does, so that its wedge gets under the
low object's edge); the fingers flex until they stop, the scoop closes; the hand lifts. The
hand's verdict, read from the finger motor alone: the tendon stopped short of where it stops on
nothing (calibrated once, with the hand empty) and still loaded above a threshold.

Push: the fingers flexed, the scoop flat on the table at the action's point, a hybrid
force–velocity straight move along the scoop's y (the push's direction β) pressing the table
with a constant force along the scoop's z."""

from __future__ import annotations

import contextlib
import math
from dataclasses import dataclass

import numpy as np

from scoopcell.behaviors.declutter.primitives import ActionOutcome
from scoopcell.behaviors.grippers.ssg_moves import release_tipping
from scoopcell.devices.errors import MotionRejected
from scoopcell.devices.interfaces import Arm, ScoopHand
from scoopcell.planners.declutter.actions import PixelAction, heading
from scoopcell.planners.declutter.heightmap import Heightmap
from scoopcell.planners.declutter.ssg_rules import (
    SsgGraspRules,
    extent_ahead_m,
    finger_dovetails,
    grasp_pose,
    object_at,
    push_frame,
    shallow_slide_m,
    tilted_slide_m,
)
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec


@dataclass(frozen=True)
class SsgDeclutterSettings:
    """Motion and verdict parameters (m, m/s, N, rad). ``bin_pose`` is T_world_H over the bin."""

    home_q_rad: tuple[float, ...]
    bin_pose: np.ndarray
    approach_m: float = 0.10
    descent_speed_m_s: float = 0.05
    contact_force_n: float = 12.0
    # a shallow scoop's slide presses its tip this hard into the table (as the ch. 3 slide
    # does): the table's give lets the wedge get under a low object's edge, which at
    # ``contact_force_n`` it pushes along
    shallow_slide_force_n: float = 25.0
    overshoot_m: float = 0.02  # a push's descent aims this far into the table
    clearance_m: float = 0.004  # the checked descent ends with the hand's lowest point this high
    slide_m: float = 0.02
    slide_speed_m_s: float = 0.05
    lift_m: float = 0.15
    lift_speed_m_s: float = 0.25
    grasp_load: float = (
        0.1  # finger motor load (fraction) that, with the tendon stopped short, says "holding"
    )
    empty_flex_margin_rad: float = math.radians(8.0)
    push_length_m: float = 0.10
    push_force_n: float = 5.0
    push_speed_m_s: float = 0.1
    release_tilt_rad: float = math.radians(50.0)


def raised(T: np.ndarray, dz_m: float) -> np.ndarray:
    """``T`` moved up by ``dz_m`` (world z)."""
    A = np.array(T, dtype=float)
    A[2, 3] += dz_m
    return A


def ssg_approach_pose(
    action: PixelAction,
    hm: Heightmap,
    spec: SoftScoopGripperSpec,
    settings: SsgDeclutterSettings,
    rules: SsgGraspRules,
) -> np.ndarray:
    """T_world_tcp above where ``action``'s primitive starts (``approach_m`` over the grasp's
    descent end or the push's start): the first pose it asks of the arm, by a joint move."""
    point = action.point_m(hm)
    if action.primitive == "grasp":
        T = grasp_pose(hm, point, action.yaw_rad, spec, rules, settings.clearance_m)[0]
    else:
        T = push_frame(point, action.yaw_rad, spec)
    return raised(T, settings.approach_m)


class SsgDeclutterPrimitives:
    """Grasp and push with the SSG (see the module doc)."""

    def __init__(
        self,
        arm: Arm,
        hand: ScoopHand,
        spec: SoftScoopGripperSpec,
        settings: SsgDeclutterSettings,
        rules: SsgGraspRules | None = None,
        empty_flex_rad: float | None = None,
    ) -> None:
        """``empty_flex_rad``: the fingers' flexion closed on nothing, when already measured."""
        self.arm, self.hand, self.spec, self.s = arm, hand, spec, settings
        self.rules = rules or SsgGraspRules()
        self._empty_flex_rad: float | None = empty_flex_rad

    def _calibrate_empty(self) -> float:
        """The fingers' flexion when they close on nothing (the hand away from everything)."""
        if self._empty_flex_rad is None:
            st = self.hand.flex_fingers(1.0)
            self._empty_flex_rad = float(np.mean(st.flex_rad))
            self.hand.extend_fingers()
        return self._empty_flex_rad

    @property
    def empty_flex_rad(self) -> float | None:
        """The fingers' flexion closed on nothing (None until measured)."""
        return self._empty_flex_rad

    def tcp_m(self) -> np.ndarray:
        """The TCP's position (world, m)."""
        return np.asarray(self.arm.tcp_pose()[:3, 3])

    def home(self) -> None:
        """Back to the home joints (out of the camera's view), the hand open."""
        self.arm.move_joints(np.asarray(self.s.home_q_rad))

    def _above(self, T: np.ndarray) -> np.ndarray:
        return raised(T, self.s.approach_m)

    def approach_pose(self, action: PixelAction, hm: Heightmap) -> np.ndarray:
        """T_world_tcp the arm first goes to (a joint move from home) to run ``action``."""
        return ssg_approach_pose(action, hm, self.spec, self.s, self.rules)

    def grasp(self, action: PixelAction, hm: Heightmap) -> ActionOutcome:
        """The grasp at ``action`` (see the module doc); ends lifted."""
        empty = self._calibrate_empty()
        point = action.point_m(hm)
        T, tip, alpha = grasp_pose(hm, point, action.yaw_rad, self.spec, self.rules, self.s.clearance_m)
        target = object_at(hm, point, self.rules)
        theta_r, theta_l = finger_dovetails(hm, T, self.spec, self.rules, target, action.yaw_rad)
        d = heading(action.yaw_rad)
        details = {
            "alpha_rad": alpha,
            "dovetail_r_rad": theta_r,
            "dovetail_l_rad": theta_l,
            "tip_behind_m": float(np.dot(point[:2] - tip[:2], d)),  # where the tip went down
            "object_pixels": float(target.sum()),
            # how far the object at the point reaches past it along β (m; NaN: no object there)
            "object_ahead_m": extent_ahead_m(hm, target, point, action.yaw_rad),
        }
        self.hand.open_scoop(wait=False)
        self.hand.extend_fingers(wait=False)
        self.hand.set_dovetails(theta_r, theta_l)
        try:
            self.arm.move_to_pose(self._above(T))
        except MotionRejected as e:
            return ActionOutcome("grasp", False, reason=f"approach refused: {e}", details=details)
        r = self.arm.guarded_move_linear(T, self.s.contact_force_n, self.s.descent_speed_m_s)
        details["contact"] = float(r.status == "contact")
        details["contact_z_m"] = float(r.T_world_tcp[2, 3])
        details["target_z_m"] = float(T[2, 3])
        # press on down to the table (a contact move: the checker's table is not in the way),
        # the tilted scoop's tip sliding forward under what it meets
        shallow = alpha <= self.rules.shallow_rad + 1e-9
        if shallow:
            slide = shallow_slide_m(
                tip, point, action.yaw_rad, details["object_ahead_m"], self.s.slide_m, self.spec, self.rules
            )
        elif alpha < math.radians(60.0):
            slide = tilted_slide_m(tip, point, action.yaw_rad, self.s.slide_m, self.rules)
        else:
            slide = 0.005
        details["slide_m"] = slide
        force = self.s.shallow_slide_force_n if shallow else self.s.contact_force_n
        end = self.arm.tcp_pose()
        end[:2, 3] += slide * heading(action.yaw_rad)
        with contextlib.suppress(MotionRejected):
            self.arm.force_move_linear(end, np.array([0.0, 0.0, -1.0]), force, self.s.slide_speed_m_s)
        details["tcp_z_m"] = float(self.arm.tcp_pose()[2, 3])
        self.hand.flex_fingers(1.0)
        self.hand.close_scoop(1.0)
        up = self.arm.tcp_pose()
        up[2, 3] += self.s.lift_m
        with contextlib.suppress(MotionRejected):
            self.arm.move_linear(up, self.s.lift_speed_m_s)
        st = self.hand.state()
        flex = float(np.mean(st.flex_rad))
        load = abs(float(st.load[2]))
        details.update({"finger_load": load, "flex_rad": flex, "empty_flex_rad": empty})
        held = load >= self.s.grasp_load and flex <= empty - self.s.empty_flex_margin_rad
        return ActionOutcome("grasp", True, motor_success=held, details=details)

    def push(self, action: PixelAction, hm: Heightmap) -> ActionOutcome:
        """The push from ``action``'s point along β (see the module doc)."""
        d = np.array([math.cos(action.yaw_rad), math.sin(action.yaw_rad), 0.0])
        T = push_frame(action.point_m(hm), action.yaw_rad, self.spec)
        self.hand.open_scoop(wait=False)
        self.hand.flex_fingers(1.0)
        try:
            self.arm.move_to_pose(self._above(T))
        except MotionRejected as e:
            return ActionOutcome("push", False, reason=f"approach refused: {e}")
        down = T.copy()
        down[2, 3] -= self.s.overshoot_m
        self.arm.guarded_move_linear(down, self.s.contact_force_n, self.s.descent_speed_m_s)
        end = self.arm.tcp_pose()
        end[:3, 3] += d * self.s.push_length_m
        try:
            self.arm.force_move_linear(
                end, np.array([0.0, 0.0, 1.0]), self.s.push_force_n, self.s.push_speed_m_s
            )
        except MotionRejected as e:
            return ActionOutcome("push", False, reason=f"push refused: {e}")
        finally:
            up = self.arm.tcp_pose()
            up[2, 3] += self.s.approach_m
            with contextlib.suppress(MotionRejected):
                self.arm.move_linear(up, self.s.lift_speed_m_s)
            self.hand.extend_fingers(wait=False)
        return ActionOutcome("push", True)

    def release(self, over_bin: bool) -> None:
        """Let go: over the bin (tipping the scoop so the object slides off) or here."""
        if over_bin:
            with contextlib.suppress(MotionRejected):
                self.arm.move_to_pose(self.s.bin_pose)
            release_tipping(self.arm, self.hand, self.s.release_tilt_rad)
        else:
            self.hand.open_scoop()
            self.hand.extend_fingers()
