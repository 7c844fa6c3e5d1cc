"""The SoftHand's top grasp of an object beside a wall (thesis ch. 6.3.3), with a designed scoop
on its palm or bare, as handlers of the states of ``behaviors.scoop_design.machine``.

How it goes: the camera's frame gives the object and the wall (``wall_scene``); the planner
gives the hand pose in O (``planners.scoop_design.hand_pose``: with a scoop its yaw, the hand
put against the wall by its scoop; bare, x = [x, y, z, γ] by the GA). With a scoop the hand is
moved along the wall's direction until the scoop's face at its hinge is ``hinge_clearance_m``
off the wall the camera saw (the model puts the scoop's face on a wall at the hull + its
thickness; the object touches the real one): pressed a little into it, the sprung scoop swings
in and presses its edge on the wall it slides down, and the edge's bevel pushes the object off it.
The hand comes down from above (backed off the wall, then onto it), descends guarded (the
digits or the scoop meeting the object or the wall stop it), closes its synergy, lifts
(straight up, then off the wall), carries to the drop-off in straight lines and opens. Frames: world, O (``WallScene``), H (the palm, the TCP)."""

from __future__ import annotations

import contextlib
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from scoopcell.behaviors.engine import EventSink
from scoopcell.behaviors.scoop_design.wall_scene import WallScene, perceive_wall_scene
from scoopcell.devices.errors import MotionRejected
from scoopcell.devices.interfaces import Arm, DepthCamera, SynergyHand
from scoopcell.planners.grippers.scoop_part import ScoopParams
from scoopcell.planners.hand_closure import TopGraspHand
from scoopcell.planners.scoop_design.hand_pose import TopGraspPlan, plan_bare, plan_with_scoop


@dataclass(frozen=True)
class TopGraspSettings:
    """Execution parameters (m, N, s). ``scoop`` is the part on the palm (None: bare);
    ``wall_top_m`` the height of the wall's top (the scoop comes down onto the wall below it);
    ``dropoff_pose``'s position is where the object is carried (the hand keeps its heading)."""

    scoop: ScoopParams | None
    dropoff_pose: np.ndarray
    wall_top_m: float
    seed: int = 0
    workspace_lo_m: tuple[float, float, float] = (0.3, -0.27, -0.02)
    workspace_hi_m: tuple[float, float, float] = (0.85, 0.27, 0.30)
    scoop_thickness_m: float = 0.004
    hinge_clearance_m: float = -0.0015  # < 0: the plate pressed this far into the wall (it swings in)
    approach_rise_m: float = 0.12  # above the grasp pose (less where the scoop would clear the wall's top)
    back_off_m: float = 0.02  # away from the wall, before coming onto it
    descend_speed_m_s: float = 0.05
    descend_force_n: float = 20.0
    lift_m: float = 0.15
    lift_speed_m_s: float = 0.1
    clear_wall_m: float = 0.06  # off the wall after the lift, before the carry
    carry_speed_m_s: float = 0.15
    effort: float = 1.0


@dataclass
class TopGraspReport:
    """How a grasp went: the final state, where it failed and why, the scene, the plan, the
    grasp pose in the world, the states visited, whether the object was in the hand at the
    drop-off, the time taken (cell clock, s)."""

    outcome: str = "failed"
    failed_in: str | None = None
    reason: str | None = None
    scene: WallScene | None = None
    plan: TopGraspPlan | None = None
    T_world_grasp: np.ndarray | None = None
    trace: list[tuple[str, str]] = field(default_factory=list)
    held_at_dropoff: bool | None = None
    duration_s: float = 0.0


def _up(T: np.ndarray, dz_m: float) -> np.ndarray:
    out = np.array(T, dtype=float)
    out[2, 3] += dz_m
    return out


class SoftHandTopGrasp:
    """The states of one top grasp (module doc) as handlers; ``held`` (optional) says whether
    the object is in the hand at the drop-off (the SoftHand has no in-hand sensor)."""

    def __init__(
        self,
        arm: Arm,
        hand: SynergyHand,
        camera: DepthCamera,
        geometry: TopGraspHand,
        settings: TopGraspSettings,
        on_event: EventSink | None = None,
        held: Callable[[], bool] | None = None,
        clock: Callable[[], float] = time.monotonic,
    ) -> None:
        self.arm, self.hand, self.camera = arm, hand, camera
        self.geometry = geometry
        self.s = settings
        self._emit = on_event or (lambda name, data: None)
        self._held = held
        self._clock = clock
        self.report = TopGraspReport()

    def handlers(self) -> dict[str, Callable[[], tuple[str, str | None]]]:
        """Each state's handler: it returns the outcome and, when not ``succeeded``, why."""
        return {
            "perceive": self._do_perceive,
            "plan": self._do_plan,
            "approach": self._do_approach,
            "descend": self._do_descend,
            "close": self._do_close,
            "lift": self._do_lift,
            "carry": self._do_carry,
            "release": self._do_release,
            "retreat": self._do_retreat,
        }

    def _do_perceive(self) -> tuple[str, str | None]:
        try:
            scene = perceive_wall_scene(
                self.camera.read_rgbd(), self.s.workspace_lo_m, self.s.workspace_hi_m, seed=self.s.seed
            )
        except ValueError as e:
            return "failed", str(e)
        self.report.scene = scene
        self._emit(
            "scene",
            {
                "wall_yaw_deg": round(math.degrees(scene.wall_yaw_rad), 1),
                "wall_distance_m": round(scene.wall_distance_m, 4),
                "extent_m": np.round(scene.obj.mesh.extents, 4).tolist(),
            },
        )
        return "succeeded", None

    def _do_plan(self) -> tuple[str, str | None]:
        scene = self.report.scene
        assert scene is not None
        if self.s.scoop is None:
            plan = plan_bare(
                scene.obj,
                self.geometry,
                scene.wall_yaw_rad,
                self.s.seed,
                wall_distance_m=scene.wall_distance_m,
            )
        else:
            plan = plan_with_scoop(scene.obj, self.geometry, self.s.scoop, scene.wall_yaw_rad)
        if plan is None:
            return "failed", "no hand pose grasps the object beside the wall"
        T = scene.T_world_object @ plan.T_object_hand
        if self.s.scoop is not None:
            T = self._off_the_wall(T, scene)
        self.report.plan, self.report.T_world_grasp = plan, T
        self._emit(
            "plan",
            {
                "gii": round(plan.gii, 4),
                "digits": plan.digit_contacts,
                "pose_m": np.round(T[:3, 3], 4).tolist(),
            },
        )
        return "succeeded", None

    def _off_the_wall(self, T: np.ndarray, scene: WallScene) -> np.ndarray:
        """The scoop's pose moved along the wall's direction from the model's wall (the hull's
        support + the scoop's thickness) to ``hinge_clearance_m`` off the seen one."""
        u = np.array([math.cos(scene.wall_yaw_rad), math.sin(scene.wall_yaw_rad)])
        verts = np.asarray(scene.obj.mesh.convex_hull.vertices)[:, :2]
        model_wall = float((verts @ u).max()) + self.s.scoop_thickness_m
        shift = model_wall - scene.wall_distance_m + self.s.hinge_clearance_m
        out = np.array(T, dtype=float)
        out[:2, 3] -= shift * u
        return out

    def _wall_direction(self) -> np.ndarray:
        assert self.report.scene is not None
        a = self.report.scene.wall_yaw_rad
        return np.array([math.cos(a), math.sin(a), 0.0])

    def _do_approach(self) -> tuple[str, str | None]:
        T = self.report.T_world_grasp
        assert T is not None
        rise = self.s.approach_rise_m
        if self.s.scoop is not None:  # the scoop's edge comes onto the wall's face, not its top
            edge = T[2, 3] - self.s.scoop.length_m
            rise = min(rise, max(self.s.wall_top_m - 0.01 - edge, 0.0))
        above = _up(T, rise)
        backed = np.array(above)
        backed[:3, 3] -= self.s.back_off_m * self._wall_direction()
        self.hand.open()
        r = self.arm.move_to_pose(backed)
        if r.status != "done":
            return "failed", f"the move above the object ended {r.status}"
        r = self.arm.move_linear(above, self.s.descend_speed_m_s)
        return (
            ("succeeded", None)
            if r.status in ("done", "contact")
            else ("failed", f"onto the wall: {r.status}")
        )

    def _do_descend(self) -> tuple[str, str | None]:
        T = self.report.T_world_grasp
        assert T is not None
        r = self.arm.guarded_move_linear(T, self.s.descend_force_n, self.s.descend_speed_m_s)
        got = self.arm.tcp_pose()[2, 3]
        self._emit("descended", {"status": r.status, "above_plan_m": round(float(got - T[2, 3]), 4)})
        return ("succeeded", None) if r.status in ("done", "contact") else ("failed", f"descent {r.status}")

    def _do_close(self) -> tuple[str, str | None]:
        st = self.hand.close(self.s.effort)
        self._emit("closed", {"mean_flex_rad": round(st.mean_flex_rad, 3), "load": round(st.load, 3)})
        return "succeeded", None

    def _do_lift(self) -> tuple[str, str | None]:
        """Straight up (the scoop slides up the wall), then away from the wall."""
        up = _up(self.arm.tcp_pose(), self.s.lift_m)
        r = self.arm.move_linear(up, self.s.lift_speed_m_s)
        if r.status != "done":
            return "failed", f"the lift ended {r.status}"
        clear = np.array(up)
        clear[:3, 3] -= self.s.clear_wall_m * self._wall_direction()
        r = self.arm.move_linear(clear, self.s.lift_speed_m_s)
        return (
            ("succeeded", None)
            if r.status == "done"
            else ("failed", f"the move off the wall ended {r.status}")
        )

    def _do_carry(self) -> tuple[str, str | None]:
        # straight lines at the lift's height, then down, the hand keeping its heading: a joint
        # move's speed scale slows its velocities, not its accelerations, and a joint move turned
        # the hand (a plush held by friction was lost in its first 0.6 s)
        over = np.array(self.arm.tcp_pose(), dtype=float)
        over[:2, 3] = np.asarray(self.s.dropoff_pose)[:2, 3]
        down = np.array(over)
        down[2, 3] = float(np.asarray(self.s.dropoff_pose)[2, 3])
        for target in (over, down):
            try:
                r = self.arm.move_linear(target, self.s.carry_speed_m_s)
            except MotionRejected:  # no straight line there (a singularity on the way): a joint move
                r = self.arm.move_to_pose(target, speed_scale=0.25)
            if r.status != "done":
                return "failed", f"the carry ended {r.status}"
        if self._held is not None:
            self.report.held_at_dropoff = self._held()
            if not self.report.held_at_dropoff:
                return "failed", "the object is not in the hand at the drop-off"
        return "succeeded", None

    def _do_release(self) -> tuple[str, str | None]:
        self.hand.open()
        return "succeeded", None

    def _do_retreat(self) -> tuple[str, str | None]:
        """Open the hand and lift clear (what fails here is reported, not raised)."""
        self.hand.open()
        with contextlib.suppress(MotionRejected):
            self.arm.move_linear(_up(self.arm.tcp_pose(), 0.08), 0.1)
        return "succeeded", None
