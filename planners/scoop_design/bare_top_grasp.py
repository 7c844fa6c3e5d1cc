"""The quasi-static top grasp of a hand with no scoop beside a wall (thesis ch. 6.3.3: the
SoftHand without its add-on, x = [x, y, z, γ]): the hand's palm centre at (x, y) from the
object's centroid, z above the lowest height it may take, turned by γ about z; its digits
close on one synergy (``planners.hand_closure``); the fitness is the hard-finger GII of the
digits' contacts (``planners.grasp_quality``), 0 where the hand interpenetrates the wall (the
palm beyond it, an open digit within ``digit_radius_m`` of it) or an open digit that would
hold the hand up comes down on the object (its axis within ``digit_radius_m`` of the hull; a
digit that leans in, ``DigitChain.leans_in``, folds onto it).

The scene, in the object frame O (z up, the table at z = 0): the object's convex hull and a
vertical wall touching it on the side at yaw γc (outward normal u_c = (cos γc, sin γc)). The
lowest palm height is the highest of: ``clearance_m`` above the object and the open digits
reaching the table."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from scoopcell.planners.grasp_quality import gii_batch, grasp_matrix_batch
from scoopcell.planners.hand_closure import ConvexBody, TopGraspHand, digit_points, first_contacts
from scoopcell.planners.objects import GraspObject
from scoopcell.planners.scoop_design.top_grasp import palm_reach_m

BARE_VARIABLES = ("x_m", "y_m", "z_above_m", "hand_yaw_rad")


def yaw_pose(xyz_m: np.ndarray, yaw_rad: float) -> np.ndarray:
    """A pose (4×4) at ``xyz_m`` turned by ``yaw_rad`` about z."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    T = np.eye(4)
    T[:3, :3] = [[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]]
    T[:3, 3] = xyz_m
    return T


@dataclass
class BareTopGraspModel:
    """The vectorised evaluation of x (P, 4) = [x, y, z above the lowest, γ] (m, rad) for one
    object and one wall yaw (module doc)."""

    obj: GraspObject
    hand: TopGraspHand
    wall_yaw_rad: float
    wall_gap_m: float = 0.001
    wall_distance_m: float | None = (
        None  # the wall this far from O's origin along u_c (seen); else at the hull + gap
    )
    clearance_m: float = 0.005
    digit_radius_m: float = 0.012  # an open digit's axis stays this far from the object and wall
    flex_steps: int = 16
    points_per_phalanx: int = 3
    max_hull_vertices: int = 100
    evaluations: int = field(default=0, init=False)

    def __post_init__(self) -> None:
        hull = self.obj.mesh.convex_hull
        self._body = ConvexBody.of(hull, self.max_hull_vertices)
        verts = np.asarray(hull.vertices)
        self._centroid = np.asarray(hull.centroid)
        self._radius_m = float(np.max(np.linalg.norm(verts - self._centroid, axis=1)))
        self._u_c = np.array([math.cos(self.wall_yaw_rad), math.sin(self.wall_yaw_rad)])
        self._wall_m = (
            float((verts[:, :2] @ self._u_c).max()) + self.wall_gap_m
            if self.wall_distance_m is None
            else self.wall_distance_m
        )
        self._digits_H = digit_points(list(self.hand.digits), self.flex_steps, self.points_per_phalanx)
        # the open digits, sampled finely: what they must clear as the hand comes down
        self._open_H = digit_points(list(self.hand.digits), 2, 4 * self.points_per_phalanx)[:, 0]
        self._props_up = np.array([not d.leans_in for d in self.hand.digits])
        self.lowest_palm_m = max(float(verts[:, 2].max()) + self.clearance_m, self.hand.open_reach_m())

    def bounds(self, reach_m: float = 0.12, rise_m: float = 0.05) -> tuple[np.ndarray, np.ndarray]:
        """The box the GA searches: the palm within ``reach_m`` of the centroid, up to
        ``rise_m`` above its lowest height, any yaw."""
        c = self._centroid[:2]
        return (
            np.array([c[0] - reach_m, c[1] - reach_m, 0.0, -math.pi]),
            np.array([c[0] + reach_m, c[1] + reach_m, rise_m, math.pi]),
        )

    def palm_pose(self, x: np.ndarray) -> np.ndarray:
        """T_object_hand (4×4) of one row x."""
        return yaw_pose(np.array([x[0], x[1], self.lowest_palm_m + x[2]], dtype=float), float(x[3]))

    def _digits_O(self, X: np.ndarray, digits_H: np.ndarray | None = None) -> np.ndarray:
        """Digit samples in H (default the synergy's steps, (D, Q, K, 3)) placed by each row."""
        H = self._digits_H if digits_H is None else digits_H
        extra = (None,) * (H.ndim - 1)
        c = np.cos(X[:, 3])[(slice(None), *extra)]
        s = np.sin(X[:, 3])[(slice(None), *extra)]
        hx, hy, hz = (H[..., i][None] for i in range(3))
        x = c * hx - s * hy + X[:, 0][(slice(None), *extra)]
        y = s * hx + c * hy + X[:, 1][(slice(None), *extra)]
        z = np.broadcast_to(hz + (self.lowest_palm_m + X[:, 2])[(slice(None), *extra)], x.shape)
        return np.stack([x, y, z], -1)

    def _palm_beyond_wall(self, X: np.ndarray) -> np.ndarray:
        return palm_reach_m(self.hand, X[:, 3], X[:, :2], self._u_c) > self._wall_m

    def evaluate(self, X: np.ndarray) -> dict[str, np.ndarray]:
        """GII, feasibility, the digits' contacts and the fitness of every row of X (P, 4)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        self.evaluations += len(X)
        pts = self._digits_O(X)
        beyond_wall = pts[..., 0] * self._u_c[0] + pts[..., 1] * self._u_c[1] > self._wall_m
        open_pts = self._digits_O(X, self._open_H)  # (P, D, K, 3): the digits as the hand comes down
        stiff = open_pts[:, self._props_up]  # a digit that leans in folds onto the object instead
        starts_on = self._body.within(stiff.reshape(len(X), -1, 3), self.digit_radius_m).any(-1)
        along_open = open_pts[..., 0] * self._u_c[0] + open_pts[..., 1] * self._u_c[1]
        open_at_wall = (along_open > self._wall_m - self.digit_radius_m).any((1, 2))
        feasible = ~self._palm_beyond_wall(X) & ~open_at_wall & ~starts_on
        closure = first_contacts(pts, self._body, (pts[..., 2] < 0.0) | beyond_wall)
        g = gii_batch(grasp_matrix_batch(closure.points_m, self._centroid, self._radius_m, closure.touches))
        gii = np.where(feasible, g, 0.0)
        return {
            "gii": gii,
            "fitness": gii,
            "feasible": feasible,
            "digit_contacts": closure.touches.sum(-1),
        }
