"""A grid of normal-force sensors on a robot's plate link, read from PyBullet's contacts (thesis
ch. 7.2.1: a 7 × 9 grid of force sensors on the SSG's scoop, normal forces only, 10 Hz from the
first non-zero force until the hand opens).

Each sample sums, per grid cell, the normal force of every contact on the plate's top face,
projected on the plate's normal: contacts with the watched object go into the object map,
contacts with the robot's own listed links (the fingers) into the finger map (the thesis's
threshold is the largest force a finger put on the plate). Contacts on the underside (the table
a scoop slides on) are not the sensors'. Positions are in the plate frame S of
``planners.contact_grid``; the plate link's own frame has the hinge at x = 0, the width along its
y (centred) and the top face at z = 0, as the SSG's scoop (``sim_cell.grippers.ssg_model``).

The support surface is watched as the thesis judged a grasp: the object's normal force on the
support body ``judge_after_s`` after the grasp ended (:meth:`grasp_ended`); none: a success.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.spatial.transform import Rotation

from scoopcell.planners.contact_grid import ForceGrid
from scoopcell.sim_cell.physics_world import PhysicsWorld


@dataclass
class PlateForceRecording:
    """One trial's samples: times (s, simulated), the object's and the fingers' (T, rows, cols)
    normal-force maps (N), and the support-surface verdict."""

    times_s: list[float] = field(default_factory=list)
    object_maps_n: list[np.ndarray] = field(default_factory=list)
    finger_maps_n: list[np.ndarray] = field(default_factory=list)
    support_force_n: float | None = None  # the object's force on the support when judged
    judged_at_s: float | None = None

    def arrays(self, grid: ForceGrid) -> dict[str, np.ndarray]:
        """The recording as arrays (for ``np.savez``)."""
        empty = np.zeros((0, grid.rows, grid.cols))
        return {
            "times_s": np.asarray(self.times_s, dtype=float),
            "object_maps_n": np.stack(self.object_maps_n) if self.object_maps_n else empty,
            "finger_maps_n": np.stack(self.finger_maps_n) if self.finger_maps_n else empty,
        }

    @property
    def support_free(self) -> bool:
        """The thesis's success rule: judged, and no force on the support surface."""
        return self.support_force_n is not None and self.support_force_n <= 1e-6


@dataclass(frozen=True)
class PlateSensorMount:
    """Where the sensors are: the robot body, its plate links (the first one's frame is the
    plate's; the others are parts of the plate fixed to it), the plate's width (m), the robot's
    links whose contacts count as fingers, the watched object and the support body."""

    robot: int
    plate_links: tuple[int, ...]
    plate_width_m: float
    finger_links: tuple[int, ...]
    object_body: int
    support_body: int


class PlateForceSensor:
    """The sensor grid on one world's plate link, sampling as a step hook every ``period_s``."""

    def __init__(
        self,
        world: PhysicsWorld,
        mount: PlateSensorMount,
        grid: ForceGrid,
        period_s: float = 0.1,
        judge_after_s: float = 3.0,
    ) -> None:
        self.world, self.mount, self.grid = world, mount, grid
        self.judge_after_s = judge_after_s
        self.recording = PlateForceRecording()
        self._started = False
        self._stopped = False
        self._ended_at_s: float | None = None
        world.add_step_hook(self._tick, period_s)

    def grasp_ended(self) -> None:
        """The grasp is done (the hand closed and lifted): judge the support ``judge_after_s`` later."""
        if self._ended_at_s is None:
            self._ended_at_s = self.world.time_s

    def stop(self) -> None:
        """The hand opens: stop recording, and judge the support now if it is not judged yet."""
        if not self._stopped:
            self._stopped = True
            self._judge()

    def support_force_n(self) -> float:
        """The object's total normal force on the support now (N)."""
        contacts = self.world.bc.getContactPoints(self.mount.object_body, self.mount.support_body)
        return float(sum(c[9] for c in contacts))

    def _judge(self) -> None:
        if self.recording.support_force_n is None:
            self.recording.support_force_n = self.support_force_n()
            self.recording.judged_at_s = self.world.time_s

    def maps_now(self) -> tuple[np.ndarray, np.ndarray]:
        """(object map, finger map) of the plate's top-face normal forces now (N)."""
        bc, m = self.world.bc, self.mount
        state = bc.getLinkState(m.robot, m.plate_links[0], computeForwardKinematics=True)
        R = Rotation.from_quat(state[5]).as_matrix()
        origin = np.asarray(state[4])
        obj = np.zeros((self.grid.rows, self.grid.cols))
        fingers = np.zeros_like(obj)
        contacts = [c for link in m.plate_links for c in bc.getContactPoints(bodyA=m.robot, linkIndexA=link)]
        for c in contacts:
            on_finger = c[2] == m.robot and c[4] in m.finger_links
            if c[2] != m.object_body and not on_finger:
                continue
            normal = R.T @ np.asarray(c[7])  # on the other body, pointing at the plate (plate link frame)
            if normal[2] > -0.5:  # not pressing on the top face
                continue
            p = R.T @ (np.asarray(c[5]) - origin)  # the contact on the plate, plate link frame
            r, col = self.grid.cell_of(p[1] + m.plate_width_m / 2, p[0])
            (fingers if on_finger else obj)[int(r), int(col)] += float(c[9]) * -normal[2]
        return obj, fingers

    def _tick(self) -> None:
        if self._ended_at_s is not None and self.world.time_s >= self._ended_at_s + self.judge_after_s:
            self._judge()
        if self._stopped:
            return
        obj, fingers = self.maps_now()
        if not self._started and obj.sum() + fingers.sum() <= 0.0:
            return
        self._started = True
        self.recording.times_s.append(self.world.time_s)
        self.recording.object_maps_n.append(obj)
        self.recording.finger_maps_n.append(fingers)
