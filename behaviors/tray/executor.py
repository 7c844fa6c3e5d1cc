"""The tray-assembly executor: works a tray order through the cell machine's nested task states,
calling the pick and place skills over the device interfaces.

It never decides what the machine allows: each state's work ends in an outcome trigger
(``succeeded``, ``failed``, ``timed_out``); a supervisor's pause is honoured at the safe states,
abort and estop preempt the running state (the arm is stopped by the machine; every device call
here is followed by a check), a device fault parks the cell in ``fault`` until ``resume`` sends
it through ``recovering`` (home, scoops open: whatever was held is re-found by scanning).
"""

from __future__ import annotations

import contextlib
import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import cv2
import numpy as np

from scoopcell.behaviors.autonomy import AutonomyPolicy
from scoopcell.behaviors.cell_machine import CellController
from scoopcell.behaviors.engine import CheckedDevice, RunnerSettings, StateRunner
from scoopcell.behaviors.top_down import T_world_tcp_down, tool_yaw
from scoopcell.behaviors.tray.machine import SAFE_STATES, outcomes_from
from scoopcell.behaviors.tray.pick_skills import (
    GraspPlan,
    PickSettings,
    best_target_plan,
    gentle_pick_settings,
    grasp,
    level_tool,
    lift,
    plan_free,
    plan_multi,
    plan_wall,
    reach,
)
from scoopcell.behaviors.tray.place_skills import PlaceSettings, TargetContainer, over_container, place
from scoopcell.behaviors.tray.reach_in import (
    back_out_and_level,
    level_tool_needed,
    lift_along_pipe,
    plan_reach_in,
    reach_in_grasp,
    reach_in_scan_pose,
    reach_in_staging_pose,
)
from scoopcell.behaviors.tray.scan import (
    Sighting,
    SourceContainer,
    free_drop_xy_m,
    scan_source,
    split_pile,
)
from scoopcell.behaviors.tray.strategy_choice import PlaceStrategy, choose_pick, free_threshold_m, item_count
from scoopcell.devices.errors import DeviceError, DeviceTimeout, MotionRejected
from scoopcell.devices.interfaces import Arm, Camera, Gripper, MoveResult
from scoopcell.planners.grippers.dsg import DoubleScoopGripperSpec
from scoopcell.planners.tray.cell_spec import ItemCatalogue
from scoopcell.vision.hsv import HsvRange

EventSink = Callable[[str, dict[str, Any]], None]


@dataclass(frozen=True)
class OrderLine:
    """One line of a tray order: ``count`` of ``item`` from ``source`` into ``target``, taking
    up to ``per_grasp`` at a time."""

    item: str
    count: int
    source: str
    target: str
    per_grasp: int = 1


@dataclass
class LineProgress:
    """How far a line got: items placed (as the controller saw it), grasps tried, retries left,
    and why items were not done."""

    line: OrderLine
    placed: int = 0
    attempts: int = 0
    failed_picks: int = 0
    given_up: int = 0
    notes: list[str] = field(default_factory=list)

    @property
    def remaining(self) -> int:
        """Items still to place."""
        return self.line.count - self.placed - self.given_up


@dataclass(frozen=True)
class TrayCell:
    """What the executor needs to know of the cell (world frame, m, rad)."""

    home_q_rad: tuple[float, ...]
    gripper: DoubleScoopGripperSpec
    T_tcp_camera: np.ndarray
    sources: dict[str, SourceContainer]
    targets: dict[str, TargetContainer]
    place_strategies: dict[str, PlaceStrategy]
    items: ItemCatalogue
    base_xy_m: np.ndarray = field(default_factory=lambda: np.zeros(2))  # the arm's base axis


@dataclass(frozen=True)
class TraySettings:
    """Pick and place settings, retries per item, and the in-hand check's threshold (fraction
    of the palm camera's pixels that must show the item's colour after the lift)."""

    pick: PickSettings = field(default_factory=PickSettings)
    place: PlaceSettings = field(default_factory=PlaceSettings)
    max_retries: int = 2
    in_hand_min_fraction: float = 0.01
    in_hand_clear_fraction: float = 0.03  # a sighting this large is on the scoops, whatever the wrist reads
    poll_s: float = 0.02
    carry_speed_scale: float = 0.5  # joint speeds while carrying food (it rolls off a fast swing)
    carry_tcp_speed_m_s: float = 0.5  # straight-line carry speed before that scale
    wait_in_fault: bool = False  # True under a supervisor (it sends resume/abort); else abort
    time_limit_s: float | None = None  # cell time for the whole order; past it the run aborts
    autonomy: AutonomyPolicy = field(default_factory=AutonomyPolicy)  # operator gates
    return_height_m: float = 0.05  # recovery: food still held is let go this far above the source floor
    # How far the wrist's reading of a load after a lift may stray (N): items lighter than
    # twice this are not counted by weight. The simulated wrist read −1.35…+0.39 N for one
    # 0.15 N meatball lifted (the passive hinges swing after a motion; empty lifts 0.03 N).
    wrist_resolution_n: float = 0.3


ARM_MOTIONS = frozenset(
    {"move_joints", "move_to_pose", "move_linear", "guarded_move_linear", "force_move_linear"}
)
GRIPPER_MOTIONS = frozenset({"open", "close"})


@dataclass
class TrayReport:
    """The outcome of a tray order as the controller saw it; the physics judge is separate."""

    lines: list[LineProgress]
    final_state: str
    cycle_s: list[float] = field(default_factory=list)
    # Items each scanned source held at its last scan, less those placed from it since.
    source_counts: dict[str, int] = field(default_factory=dict)

    @property
    def done(self) -> bool:
        """Every item of the order placed."""
        return all(p.remaining == 0 and p.given_up == 0 for p in self.lines)


class TrayAssembly:
    """Runs a tray order on the cell machine (see module doc). ``run`` blocks until the
    machine reaches ``done``, ``idle`` (aborted) or ``estopped``."""

    def __init__(
        self,
        arm: Arm,
        gripper: Gripper,
        camera: Camera,
        cell: TrayCell,
        order: list[OrderLine],
        controller: CellController,
        settings: TraySettings | None = None,
        on_event: EventSink | None = None,
        clock: Callable[[], float] = time.monotonic,
        progress: list[LineProgress] | None = None,
        resuming: bool = False,
        interrupted_state: str | None = None,
        in_hand: int = 0,
    ) -> None:
        """``progress`` continues an order (what a crashed controller's log says was done);
        ``resuming`` makes the first homing a recovery (food left in the scoops by the crash
        goes back into its source, to be found again by the scan); ``interrupted_state`` and
        ``in_hand`` say what the crashed controller was doing and with how many items."""
        self._runner = StateRunner(controller, self, RunnerSettings(), outcomes_from)  # replaced in run
        self.arm: Arm = CheckedDevice(arm, ARM_MOTIONS, self._check, stop=arm.stop)
        self.gripper: Gripper = CheckedDevice(gripper, GRIPPER_MOTIONS, self._check)
        self.camera = camera
        self.cell = cell
        self.progress = progress if progress is not None else [LineProgress(line) for line in order]
        self._resuming = resuming
        self.ctl = controller
        self.s = settings or TraySettings()
        self._emit = on_event or (lambda name, data: None)
        self._clock = clock
        self._sightings: list[Sighting] = []
        self._sightings_of = ""  # the source they were seen in
        self._last_source: SourceContainer | None = None  # the source the arm last went to
        # Claims not yet checked against the source: (line, source, items and outlines seen
        # there before the pick, where the picked item lay (world xy; None for a group), items
        # claimed).
        self._unverified: list[tuple[LineProgress, str, int, int, np.ndarray | None, int]] = []
        self._seen_before_pick: tuple[int, int, np.ndarray | None] = (0, 0, None)
        self._plan: GraspPlan | None = None
        self._target: Sighting | None = None
        self._tried_xy_m: list[np.ndarray] = []  # items whose grasp failed (this line, world xy)
        self._in_hand = in_hand
        self._held_faintly = False  # held on a faint palm-camera sighting alone (see _do_lift)
        self._interrupted = interrupted_state
        self._cycle_t0: float | None = None
        self.cycle_s: list[float] = []
        self.source_counts: dict[str, int] = {}  # see TrayReport

    # -- the runner's contract (behaviors.engine.TaskExecutor) --------------------------
    def run(self) -> TrayReport:
        """Drive the machine until it rests (done, idle after an abort, estopped)."""
        runner = StateRunner(
            self.ctl,
            self,
            RunnerSettings(
                safe_states=frozenset(SAFE_STATES),
                wait_in_fault=self.s.wait_in_fault,
                time_limit_s=self.s.time_limit_s,
                autonomy=self.s.autonomy,
                poll_s=self.s.poll_s,
            ),
            outcomes_from,
            self._emit,
            self._clock,
        )
        self._runner = runner
        final = runner.run()
        return TrayReport(self.progress, final, self.cycle_s, dict(self.source_counts))

    def handlers(self) -> dict[str, Callable[[], str]]:
        """Each tray state's handler (the tray machine's states)."""
        return {
            "home": self._do_home,
            "approach": self._do_approach,
            "scan": self._do_scan,
            "choose": self._do_choose,
            "pick": self._do_pick,
            "lift": self._do_lift,
            "transfer": self._do_transfer,
            "place": self._do_place,
            "next": self._do_next,
        }

    def go_home(self) -> None:
        """Homing; after a crash (``resuming``) a recovery first."""
        if self._resuming:
            self._recover()
            self._resuming = False
        else:
            self._go_home()

    def recover(self) -> None:
        """After a fault or an estop: see ``_recover``."""
        self._recover()

    def safe_stop(self) -> None:
        """On abort: the machine stopped the arm; hold the gripper where it is."""
        with contextlib.suppress(DeviceError):
            self.gripper.stop()

    def timed_out(self, state: str, error: DeviceTimeout) -> str:
        """A timed-out pick or lift counts as a failed pick."""
        if state in ("pick", "lift"):
            self._count_failed_pick(f"timed out in {state}")
        return "timed_out"

    def _check(self, result: MoveResult | None = None) -> None:
        """Raise Preempted when the cell left running (or a motion was stopped under it)."""
        self._runner.check(result)

    # -- helpers ----------------------------------------------------------------------------
    def _line(self) -> LineProgress | None:
        return next((p for p in self.progress if p.remaining > 0), None)

    def _go_home(self) -> None:
        src = self._last_source
        if src is not None and src.roof_z_m is not None:
            self._leave_shelf(src, src.roof_z_m)
        self._check(self.arm.move_joints(np.asarray(self.cell.home_q_rad)))

    def _leave_shelf(self, src: SourceContainer, roof_z_m: float) -> None:
        """Before a joint move home from near a roofed source (whose sweep would catch the
        shelf): a tool tilted in comes out along its pipe and turns level, then goes straight
        out to the robot's side and up over the board's height."""
        with contextlib.suppress(MotionRejected):
            if level_tool_needed(self.arm):
                back_out_and_level(self.arm, src)
            here = self.arm.tcp_pose()
            near = float(np.hypot(*(here[:2, 3] - np.asarray(src.centre_xy_m)))) < 0.45
            if not near or here[2, 3] >= roof_z_m + 0.15:
                return
            here[:2, 3] -= 0.2 * np.asarray(src.reach_in_xy)
            self._check(reach(self.arm, here))
            here[2, 3] = roof_z_m + 0.15
            self._check(reach(self.arm, here))

    def _recover(self) -> None:
        """Back to a safe home before anything else moves (after a fault, an estop, a crash):
        clear whatever motion is left, lift clear where the arm is; food the scoops still
        hold is carried level back over its source container and let go there, so the next
        scan finds it; then home. If the cell stopped while placing and the scoops are empty,
        the food went where it was being placed, and is counted so."""
        with contextlib.suppress(DeviceError):
            self.arm.stop()  # a motion a dead controller left running
        interrupted = self._interrupted or self.ctl.last_task_state
        self._interrupted = None
        here = self.arm.tcp_pose()
        up = here.copy()
        up[2, 3] = min(here[2, 3] + 0.05, 1.0)
        # Already clear, or no straight way up: the joint move below is checked itself.
        with contextlib.suppress(MotionRejected):
            self._check(self.arm.move_linear(up))
        p = self._line()
        held = p is not None and self._food_in_scoops(p.line.item)
        if p is not None and interrupted == "place" and not held:
            self._count_placed(p, max(self._in_hand, 1), "released before the interruption")
        elif p is not None and held:
            self._return_to_source(p)
        self._go_home()
        self._in_hand = 0
        self._emit("recovered", {"interrupted": interrupted, "held": held})

    def _food_in_scoops(self, item: str) -> bool:
        """Whether the palm camera sees the item on closed scoops (open scoops hold nothing)."""
        g = self.cell.gripper
        if self.gripper.state().opening_m > 0.5 * 2.0 * g.tip_half_opening_m(g.max_open_rad):
            return False
        return self._in_hand_fraction(item) >= self.s.in_hand_min_fraction

    def _return_to_source(self, p: LineProgress) -> None:
        """Carry held food level over its source container and let it go just above the floor,
        clear of the items the last scan saw there (``free_drop_xy_m``)."""
        src = self.cell.sources[p.line.source]
        g = self.cell.gripper
        radius = free_threshold_m(2 * src.half_size_m[0], 2.0 * g.tip_half_opening_m(g.max_open_rad))
        xy = free_drop_xy_m(src, self._sightings if self._sightings_of == src.name else [], 0.8 * radius)
        yaw = tool_yaw(self.arm.tcp_pose())
        over = T_world_tcp_down((*xy, src.floor_z_m + self.s.pick.scan_height_m), yaw)
        self._carry_to(over)
        low = T_world_tcp_down((*xy, src.floor_z_m + self.s.return_height_m), yaw)
        with contextlib.suppress(MotionRejected):  # too low to reach: let go from above
            self._check(self.arm.move_linear(low, self.s.carry_speed_scale * self.s.carry_tcp_speed_m_s))
        self.gripper.open(self.s.place.open_opening_m)
        self._check(self.arm.move_linear(over))
        self._emit("returned_to_source", {"item": p.line.item, "source": src.name})

    def _carry_to(self, T_world_tcp: np.ndarray) -> None:
        """Carry food to ``T_world_tcp`` keeping the scoops level: a straight line if there is
        one; else swing the base joint alone to the target's bearing (a top-down tool turns
        about the vertical and stays level) and go on in a straight line. A plain joint move
        tilts the tool on the way and the food slides off; it is the last resort."""
        carry = self.s.carry_speed_scale
        v = carry * self.s.carry_tcp_speed_m_s
        try:
            self._check(self.arm.move_linear(T_world_tcp, v))
            return
        except MotionRejected:
            pass
        q = self.arm.joint_state().q_rad
        here = self.arm.tcp_pose()[:2, 3] - self.cell.base_xy_m
        there = np.asarray(T_world_tcp)[:2, 3] - self.cell.base_xy_m
        turn = math.remainder(math.atan2(there[1], there[0]) - math.atan2(here[1], here[0]), 2 * math.pi)
        for d in (turn, turn - math.copysign(2 * math.pi, turn)):
            swung = q.copy()
            swung[0] += d
            try:
                self._check(self.arm.move_joints(swung, carry))
                self._check(self.arm.move_linear(T_world_tcp, v))
                return
            except MotionRejected:
                continue
        self._check(self._joint_move_via_home(T_world_tcp, carry))

    def _joint_move_via_home(self, T_world_tcp: np.ndarray, speed_scale: float = 1.0) -> MoveResult:
        """A checked joint move to ``T_world_tcp``; when the direct one would sweep through an
        obstacle, by way of the home configuration (collision-free by construction)."""
        try:
            return self.arm.move_to_pose(T_world_tcp, speed_scale)
        except MotionRejected:
            self._check(self.arm.move_joints(np.asarray(self.cell.home_q_rad), speed_scale))
            return self.arm.move_to_pose(T_world_tcp, speed_scale)

    def _count_failed_pick(self, why: str) -> None:
        p = self._line()
        if p is None:
            return
        p.failed_picks += 1
        p.notes.append(why)
        if self._target is not None:
            self._tried_xy_m.append(np.asarray(self._target.centre_m[:2], dtype=float))
        if p.failed_picks > self.s.max_retries:
            n = p.remaining
            p.given_up += n
            p.notes.append(f"gave up on {n} after {p.failed_picks} failed picks")
            self._emit(
                "line_given_up",
                {"line": self.progress.index(p), "item": p.line.item, "target": p.line.target, "not_done": n},
            )
            p.failed_picks = 0
            self._tried_xy_m.clear()

    def _give_up_line(self, p: LineProgress, why: str) -> None:
        """Record the rest of line ``p`` as not done, with the reason."""
        n = p.remaining
        p.given_up += n
        p.notes.append(why)
        self._emit(
            "line_given_up",
            {
                "line": self.progress.index(p),
                "item": p.line.item,
                "target": p.line.target,
                "not_done": n,
                "reason": why,
            },
        )

    # -- the states -------------------------------------------------------------------------
    def _go_to_scan(self, src: SourceContainer) -> None:
        """To where the palm camera looks into ``src``: straight down from above its centre; or,
        when a shelf board roofs it, tilted in from its open side, by way of a staging pose in
        front of the shelf and a straight line in."""
        self._last_source = src
        if not src.roofed:
            self._check(
                self._joint_move_via_home(
                    T_world_tcp_down(
                        (*src.centre_xy_m, src.floor_z_m + self.s.pick.scan_height_m), src.long_axis_yaw_rad
                    )
                )
            )
            return
        self._check(self._joint_move_via_home(reach_in_staging_pose(src, self.s.pick)))
        self._check(reach(self.arm, reach_in_scan_pose(src, self.s.pick)))

    def _do_home(self) -> str:
        self._go_home()
        return "succeeded"

    def _do_approach(self) -> str:
        p = self._line()
        if p is None:
            return "succeeded"
        src = self.cell.sources[p.line.source]
        if self._cycle_t0 is None:
            self._cycle_t0 = self._clock()
        try:
            self._go_to_scan(src)
        except MotionRejected as e:  # the cell's geometry, not a fault: resume would repeat it
            self._check()
            self._give_up_line(p, f"{src.name} is out of reach for the scan: {e}")
            return "failed"
        self.gripper.open(2.0 * self.cell.gripper.tip_half_opening_m(self.cell.gripper.max_open_rad))
        self._check()
        return "succeeded"

    def _do_scan(self) -> str:
        p = self._line()
        if p is None:
            return "failed"
        src = self.cell.sources[p.line.source]
        spec = self.cell.items.get(p.line.item)
        self._sightings = scan_source(
            self.camera, self.arm.tcp_pose(), self.cell.T_tcp_camera, src, spec.height_m
        )
        self._sightings_of = src.name
        self._check_claims(src.name)
        self.source_counts[src.name] = sum(
            item_count(s.detection, spec.top_area_m2, spec.footprint_box_m2) for s in self._sightings
        )
        self._emit(
            "scanned",
            {
                "source": src.name,
                "seen": len(self._sightings),
                "items": self.source_counts[src.name],
                "centres_m": [np.round(s.centre_m, 4).tolist() for s in self._sightings],
            },
        )
        if not self._sightings:
            self._give_up_line(p, f"no {p.line.item} seen in {src.name}")
            return "failed"
        return "succeeded"

    def _do_choose(self) -> str:
        p = self._line()
        assert p is not None
        src = self.cell.sources[p.line.source]
        g = self.cell.gripper
        spec = self.cell.items.get(p.line.item)
        wanted = min(p.line.per_grasp, p.remaining)
        max_open = 2.0 * g.tip_half_opening_m(g.max_open_rad)
        # A row of touching items holding more than the line wants would be taken whole: seen
        # as its items, one can be separated from the rest.
        long_m, short_m = spec.footprint_m
        split: list[Sighting] = []
        for sg in self._sightings:
            k = item_count(sg.detection, spec.top_area_m2, spec.footprint_box_m2)
            split += split_pile(sg, k, long_m, short_m, src) if k > wanted else [sg]
        self._sightings = split
        try:
            choice = choose_pick(
                [s.detection for s in self._sightings],
                wanted,
                2 * src.half_size_m[0],
                max_open,
                spec.top_area_m2,
                spec.footprint_box_m2,
            )
        except ValueError as e:
            self._count_failed_pick(str(e))
            return "failed"
        chosen = [s for s in self._sightings if s.detection in choice.items]
        self._seen_before_pick = (
            self.source_counts.get(src.name, 0),
            len(self._sightings),
            np.asarray(chosen[0].centre_m[:2], dtype=float) if len(chosen) == 1 else None,
        )
        ref = tool_yaw(self.arm.tcp_pose())
        ps = self.s.pick
        if src.roofed:
            plan = plan_reach_in(choice.strategy, chosen, g, ps, src)
        elif choice.strategy == "free":
            plan = plan_free(chosen[0], ref, g, ps)
        elif choice.strategy == "wall":
            plan = plan_wall(chosen[0], ref, g, ps, src)
        elif choice.strategy == "target":
            plan, target = best_target_plan(self._sightings, ref, g, ps, src, self._tried_xy_m)
            chosen = [target]
        else:
            plan = plan_multi(chosen, ref, g, ps, src, spec.footprint_m[0])
        seen = sum(item_count(s.detection, spec.top_area_m2, spec.footprint_box_m2) for s in chosen)
        self._in_hand = min(seen, wanted) if choice.strategy == "multi" else 1
        self._plan = plan
        self._target = chosen[0] if len(chosen) == 1 else None
        self._emit(
            "strategy",
            {
                "pick": choice.strategy,
                "reason": choice.reason,
                "centre_xy_m": [round(v, 4) for v in plan.centre_xy_m],
                "yaw_rad": round(plan.yaw_rad, 4),
                "opening_m": round(plan.opening_m, 4),
                "expect_items": self._in_hand,
            },
        )
        return "succeeded"

    def _do_pick(self) -> str:
        p = self._line()
        assert p is not None and self._plan is not None
        p.attempts += 1
        src = self.cell.sources[p.line.source]
        item = self.cell.items.get(p.line.item)
        gentle = gentle_pick_settings(
            self.s.pick, item.compliance.damage_force_n, self.cell.gripper, item.side_contact_height_m
        )
        try:
            try:
                r = (reach_in_grasp if self._plan.reach_in else grasp)(
                    self.arm, self.gripper, self._plan, src, gentle
                )
            except MotionRejected as e:
                if self._plan.strategy in ("wall", "multi") or self._target is None or self._plan.reach_in:
                    raise  # a wall grasp is for one item: a group stays a failed pick
                # A top grasp whose open scoops would meet a wall: the wall grasp instead.
                self._check()
                self._emit("strategy", {"pick": "wall", "reason": f"top grasp refused ({e})"})
                self._plan = plan_wall(
                    self._target, tool_yaw(self.arm.tcp_pose()), self.cell.gripper, self.s.pick, src
                )
                r = grasp(self.arm, self.gripper, self._plan, src, gentle)
        except MotionRejected as e:
            self._check()
            self._emit("pick_failed", {"reason": f"motion refused: {e}"})
            self._count_failed_pick(f"motion refused: {e}")
            return "failed"
        self._check(r)
        return "succeeded"

    def _do_lift(self) -> str:
        p = self._line()
        assert p is not None and self._plan is not None
        src = self.cell.sources[p.line.source]
        try:
            if src.roofed:
                self._check(lift_along_pipe(self.arm, self.s.pick.reach_in_lift_m))
            else:
                self._check(lift(self.arm, src, self.s.pick))
        except MotionRejected as e:
            self._check()
            self._count_failed_pick(f"no way up from the grasp: {e}")
            self.gripper.open(self.s.place.open_opening_m)
            return "failed"
        carried_n = self._carried_weight_n()  # before levelling: in the tare's orientation
        if src.roofed:
            try:
                levelled = back_out_and_level(self.arm, src)
            except MotionRejected as e:
                self._check()
                self._count_failed_pick(f"no way out from under the board: {e}")
                return "failed"
        else:
            levelled = level_tool(self.arm)
        if levelled is not None:
            self._check(levelled)
        fraction = self._in_hand_fraction(p.line.item)
        weight_n = self.cell.items.get(p.line.item).mass_kg * 9.81
        # Held when the palm camera sees the item on the scoops, or the wrist feels at least
        # half its weight (the camera sees only the scoops' middle; the sensor sees all).
        # A reading far above what the grasp can weigh is not food but a residual push (a
        # scoop dragging on a wall after a wall grasp): it does not count as held.
        weighed = 0.5 * weight_n <= carried_n <= 2.5 * weight_n * max(self._in_hand, 1)
        # A faint camera reading can be the item left below, seen past the scoops: where the
        # item weighs well above the wrist's resolution and the wrist reads nothing (neither
        # its weight nor a push), the faint sighting does not count.
        weighable = weight_n >= 2.0 * self.s.wrist_resolution_n
        weighs_nothing = weighable and abs(carried_n) < 0.5 * weight_n
        seen = fraction >= self.s.in_hand_min_fraction
        clearly_seen = fraction >= self.s.in_hand_clear_fraction
        held = clearly_seen or weighed or (seen and not weighs_nothing)
        # Held on a faint sighting alone: looked at again over the target, where what lies
        # below is not the source any more.
        self._held_faintly = held and not clearly_seen and not weighed
        self._emit(
            "in_hand",
            {
                "item": p.line.item,
                "held": held,
                "pixel_fraction": round(fraction, 4),
                "carried_n": round(carried_n, 3),
            },
        )
        if not held:
            self._count_failed_pick("nothing in the scoops after the lift")
            self.gripper.open(self.s.place.open_opening_m)
            return "failed"
        by_weight = round(carried_n / weight_n)
        wanted = min(p.line.per_grasp, p.remaining)
        # Not after a wall grasp: it takes one item, and its scoop dragging on the wall reads high.
        if weighable and self._plan.strategy != "wall" and by_weight > wanted:
            # More came along than the line wants (a neighbour scooped with the target): all of
            # it back into the source, and try again — a tray with too much is wrong too.
            self._emit("too_many_in_hand", {"item": p.line.item, "weighed": by_weight, "wanted": wanted})
            self._return_to_source(p)
            self._count_failed_pick(f"took {by_weight} {p.line.item}, the line wanted {wanted}")
            return "failed"
        if self._in_hand > 1 and weighed:
            # A multi grasp: the weight tells how many came along; the rest stay in the order.
            self._in_hand = min(max(by_weight, 1), self._in_hand)
        return "succeeded"

    def _carried_weight_n(self) -> float:
        """The downward force (N, world) the wrist feels beyond the tare of the last guarded
        move, which every grasp starts in free air with the scoops empty, in the orientation
        it still has."""
        w = self.arm.wrench()
        R = self.arm.tcp_pose()[:3, :3]  # the tool frame is the flange's, shifted along z
        return -float((R @ np.asarray(w.force_n))[2])

    def _in_hand_fraction(self, item: str) -> float:
        """Fraction of the palm camera's pixels showing the item's colour (it looks down onto
        the closed scoops)."""
        frame = self.camera.read()
        spec = self.cell.items.get(item)
        r, g, b = spec.colour_rgb
        rng = HsvRange.around_rgb((r, g, b))
        hsv = cv2.cvtColor(frame.image_bgr, cv2.COLOR_BGR2HSV)
        mask = cv2.inRange(hsv, np.array(rng.low, np.uint8), np.array(rng.high, np.uint8))
        return float(np.count_nonzero(mask)) / mask.size

    def _do_transfer(self) -> str:
        p = self._line()
        assert p is not None
        dst = self.cell.targets[p.line.target]
        ref = tool_yaw(self.arm.tcp_pose())
        over = over_container(dst, ref, self.s.place)
        # Carrying food: a straight line keeps the scoops level all the way; a joint move does
        # not (food slides off a plate that tilts), so it is the fallback, then by way of home.
        try:
            self._carry_to(over)
        except MotionRejected as e:
            self._check()
            self._emit("place_failed", {"target": dst.name, "reason": f"no way to the target: {e}"})
            self._in_hand = 0
            return "failed"
        self._emit("over_target", {"target": dst.name, "xyz_m": np.round(over[:3, 3], 4).tolist()})
        if self._held_faintly and self._in_hand_fraction(p.line.item) < self.s.in_hand_min_fraction:
            # Seen faintly at the lift and not at all here: food left in the source seen past
            # the scoops, or food hidden on them. Not placed: whatever is on the scoops goes
            # back to the source (let go over the target it would be an item nobody counted).
            self._emit("not_in_hand_at_target", {"item": p.line.item, "target": dst.name})
            try:
                self._return_to_source(p)
            except MotionRejected:
                self._check()
                self.gripper.open(self.s.place.open_opening_m)
            self._count_failed_pick("not seen on the scoops over the target")
            self._in_hand = 0
            return "failed"
        return "succeeded"

    def _do_place(self) -> str:
        p = self._line()
        assert p is not None
        dst = self.cell.targets[p.line.target]
        strategy = self.cell.place_strategies[dst.name]
        self._emit("placing", {"line": self.progress.index(p), "target": dst.name, "count": self._in_hand})
        try:
            place(self.arm, self.gripper, strategy, dst, self.cell.gripper, self.s.place)
        except MotionRejected as e:
            # Nothing moved for the refused motion: release from where the arm is, over the
            # container, rather than carry the food back.
            self._check()
            self._emit("place_failed", {"target": dst.name, "reason": str(e)})
            self.gripper.open(self.s.place.open_opening_m)
            self._in_hand = 0
            return "failed"
        self._check()
        released = self._released_count(p.line.item, dst.name)
        if released == 0:  # still on the scoops: let go once more over the container
            self.gripper.open(self.s.place.open_opening_m)
            self.gripper.close()
            self._check()
            released = self._released_count(p.line.item, dst.name)
        if released == 0:
            self._emit("place_failed", {"target": dst.name, "reason": "the food is still on the scoops"})
            self._in_hand = 0
            return "failed"
        self._count_placed(p, released, strategy)
        self._unverified.append((p, p.line.source, *self._seen_before_pick, released))
        return "succeeded"

    def _released_count(self, item: str, target: str) -> int:
        """How many of the items in hand left the scoops at the release, as the palm camera
        sees it looking down on the closed scoops: all of them when it sees no food there,
        one fewer when it does. (Not the wrist: re-zeroed over the target, the simulated one
        read -1.4 to +0.45 N after the release of a 0.15 N meatball that had left — the
        passive hinges swing after a motion; the lift's weighing, zeroed just before a grasp,
        is the one that counts.) Emits ``release_check``."""
        n = max(self._in_hand, 1)
        fraction = self._in_hand_fraction(item)
        released = n - 1 if fraction >= self.s.in_hand_min_fraction else n
        self._emit(
            "release_check", {"target": target, "pixel_fraction": round(fraction, 4), "released": released}
        )
        return released

    def _count_placed(self, p: LineProgress, count: int, strategy: str) -> None:
        """Record ``count`` items of line ``p`` placed (the event a resumed run counts)."""
        n = min(count, p.remaining)
        p.placed += n
        if p.line.source in self.source_counts:
            self.source_counts[p.line.source] = max(0, self.source_counts[p.line.source] - n)
        p.failed_picks = 0
        self._tried_xy_m.clear()  # the source has changed: every item may be tried again
        if self._cycle_t0 is not None:
            self.cycle_s.append(self._clock() - self._cycle_t0)
            self._cycle_t0 = None
        self._emit(
            "placed",
            {
                "line": self.progress.index(p),
                "item": p.line.item,
                "target": p.line.target,
                "strategy": strategy,
                "count": n,
            },
        )
        self._in_hand = 0

    def _do_next(self) -> str:
        if self._line() is None and self._unverified:
            self._verify_at_sources()
        return "more" if self._line() is not None else "finished"

    def _verify_at_sources(self) -> None:
        """Before the order is called done: look into each source that claims came from (the
        scan pose above it) and check them there (``_check_claims``)."""
        for name in dict.fromkeys(u[1] for u in self._unverified):
            src = self.cell.sources[name]
            try:
                self._go_to_scan(src)
            except MotionRejected:
                self._check()
                continue  # it was reached for the pick; if not now, the claim stands unchecked
            g = self.cell.gripper
            self.gripper.open(2.0 * g.tip_half_opening_m(g.max_open_rad))  # the camera looks between them
            self._check()
            line = next(u[0] for u in self._unverified if u[1] == name)
            spec = self.cell.items.get(line.line.item)
            self._sightings = scan_source(
                self.camera, self.arm.tcp_pose(), self.cell.T_tcp_camera, src, spec.height_m
            )
            self._sightings_of = name
            self.source_counts[name] = sum(
                item_count(s.detection, spec.top_area_m2, spec.footprint_box_m2) for s in self._sightings
            )
            self._check_claims(name)

    def _check_claims(self, source: str, spot_radius_m: float = 0.02) -> None:
        """The claims from ``source`` against what its last scan saw (every pick from a source
        starts with a scan of it, so one claim waits per source): when neither fewer items nor
        fewer outlines lie there than before the pick it came from, and an item lies where the
        picked one lay (``spot_radius_m``; an item that was hidden and shows now lies
        elsewhere), nothing left the source — the claim is retracted (``placed_retracted``)
        and the item goes back on the order."""
        items_now, outlines_now = self.source_counts.get(source, 0), len(self._sightings)
        keep = []
        for claim in self._unverified:
            p, src, items_before, outlines_before, spot, n = claim
            if src != source:
                keep.append(claim)
                continue
            there = spot is None or any(
                float(np.hypot(*(np.asarray(sg.centre_m[:2]) - spot))) <= spot_radius_m
                for sg in self._sightings
            )
            if items_now >= items_before and outlines_now >= outlines_before and there:
                p.placed -= n
                p.notes.append(f"{n} claimed placed still seen in {source}: retracted")
                self._emit(
                    "placed_retracted",
                    {"line": self.progress.index(p), "item": p.line.item, "count": n, "source": source},
                )
        self._unverified = keep
