"""The quasi-static top grasp with a scoop beside a wall (thesis ch. 6.2.2, Eq. 6.1): for one
object and a wall at yaw γc, the fitness of x = [δx, δy, l, w, γs, γh] is
GII + 1 / (1 + Δγ), Δγ = |γh + γs − γc| (wrapped to [0, π]), and 0 where the grasp is
infeasible.

The scene, in the object frame O (z up, the table at z = 0): the object's convex hull; a
vertical wall touching it on the side at yaw γc (its outward normal u_c = (cos γc, sin γc)),
set back by the scoop's thickness (the scoop slides down between them); the hand above,
turned by γh, its scoop a vertical plate hanging from the palm — centre (δx, δy) in H, normal
u_s at yaw ψ = γh + γs, width w, length l down from the palm (cut at the table).

How a candidate is placed and closed (what "quasi-static" means here):

1. The hand is centred on the object along the wall and moved toward it until the scoop's
   outer face reaches the wall (a plate not parallel to the wall touches it with a corner).
2. The hand goes down until the palm is ``clearance_m`` above the object, the scoop's lower
   edge is at the table, or the open digits reach the table — the highest of the three.
3. A scoop that cuts into the object, or a palm beyond the wall, is infeasible.
4. The digits close (``planners.hand_closure``): the object, pushed by them, slides toward the
   scoop until it leans on it (at most ``max_slide_m``; farther, it does not reach the scoop).
   A digit stops at the object (a contact), the table, the wall or the scoop.
5. The contacts — the scoop's (the centroid of the plate's face where the object touches it),
   and each digit's — give the hard-finger grasp matrix about the object's centroid and its
   GII (``planners.grasp_quality``).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from scoopcell.planners.grasp_quality import gii_batch, grasp_matrix_batch
from scoopcell.planners.hand_closure import ConvexBody, TopGraspHand, digit_points, first_contacts
from scoopcell.planners.objects import GraspObject


def wrapped_abs_rad(a: np.ndarray) -> np.ndarray:
    """|a| wrapped to [0, π]."""
    return np.asarray(np.abs((np.asarray(a) + np.pi) % (2 * np.pi) - np.pi))


def alignment_term(hand_yaw_rad: np.ndarray, scoop_yaw_rad: np.ndarray, wall_yaw_rad: float) -> np.ndarray:
    """The scoop term of Eq. 6.1, 1 / (1 + |γh + γs − γc|): 1 with the scoop parallel to the wall."""
    return np.asarray(
        1.0 / (1.0 + wrapped_abs_rad(np.asarray(hand_yaw_rad) + np.asarray(scoop_yaw_rad) - wall_yaw_rad))
    )


def _unit(a: np.ndarray) -> np.ndarray:
    return np.stack([np.cos(a), np.sin(a)], -1)


def palm_reach_m(hand: TopGraspHand, yaw_rad: np.ndarray, xy_m: np.ndarray, u: np.ndarray) -> np.ndarray:
    """How far along the unit vector ``u`` (2,) the palm's footprint reaches (P,), for palms at
    ``xy_m`` (P, 2) turned by ``yaw_rad`` (P,) in O (m)."""
    x0, x1 = hand.palm_x_m
    hw = hand.palm_half_width_m
    corners = np.array([[x0, -hw], [x0, hw], [x1, -hw], [x1, hw]])
    c, s = np.cos(yaw_rad), np.sin(yaw_rad)
    cx = c[:, None] * corners[:, 0] - s[:, None] * corners[:, 1] + xy_m[:, None, 0]
    cy = s[:, None] * corners[:, 0] + c[:, None] * corners[:, 1] + xy_m[:, None, 1]
    return np.asarray((cx * u[0] + cy * u[1]).max(-1))


@dataclass
class TopScoopGraspModel:
    """The vectorised evaluation of x (P, 6) for one object and one wall yaw (see the module
    doc). Units: m, rad."""

    obj: GraspObject
    hand: TopGraspHand
    wall_yaw_rad: float
    scoop_thickness_m: float = 0.004
    clearance_m: float = 0.005
    max_slide_m: float = 0.02
    touch_depth_m: float = 0.0015  # an object this close to the scoop's face leans on it
    flex_steps: int = 16
    points_per_phalanx: int = 3
    max_hull_vertices: int = 100
    cut_tolerance_m: float = 0.002  # a scoop this little into the object's (coarse) hull does not cut it
    plate_grid: tuple[int, int] = (9, 9)  # across the width, down the length
    # A departure from Eq. 6.1: among grasps of equal GII, the smaller scoop (lighter, it fits
    # where a larger one does not). Without it the GII is flat in l, w and δy wherever the
    # scoop reaches the object, and the GA's optima there are noise (BIC then finds one broad
    # cluster). The fraction of the largest plate (0.12 × 0.10 m) times this is subtracted.
    size_weight: float = 0.05
    evaluations: int = field(default=0, init=False)

    def __post_init__(self) -> None:
        hull = self.obj.mesh.convex_hull
        self._body = ConvexBody.of(hull, self.max_hull_vertices)
        self._verts = np.asarray(hull.vertices)
        self._centroid = np.asarray(hull.centroid)
        self._radius_m = float(np.max(np.linalg.norm(self._verts - self._centroid, axis=1)))
        self._top_m = float(self._verts[:, 2].max())
        self._digits_H = digit_points(list(self.hand.digits), self.flex_steps, self.points_per_phalanx)
        self._reach_m = self.hand.open_reach_m()
        self._u_c = _unit(np.asarray(self.wall_yaw_rad))
        # the wall's offset along u_c from O's origin: the object's support, plus the scoop
        self._wall_m = float((self._verts[:, :2] @ self._u_c).max()) + self.scoop_thickness_m

    def _support_m(self, u: np.ndarray) -> np.ndarray:
        """The object's support along each horizontal unit vector u (P, 2), from O's origin."""
        return np.asarray((u @ self._verts[:, :2].T).max(-1))

    def place(self, X: np.ndarray) -> dict[str, np.ndarray]:
        """Steps 1–2: the palm centre p_H (P, 3) in O, the scoop's centre on its inner face
        (P, 2) and its frame u_s, e_s (P, 2)."""
        dx, dy, length, width = X[:, 0], X[:, 1], X[:, 2], X[:, 3]
        psi = X[:, 5] + X[:, 4]
        u_s, e_s = _unit(psi), _unit(psi + np.pi / 2)
        c, s = np.cos(X[:, 5]), np.sin(X[:, 5])
        plate_H = np.stack([c * dx - s * dy, s * dx + c * dy], -1)  # R(γh)·δ
        centre = self._centroid[:2]
        ends = (
            plate_H[:, None]
            + np.stack([1.0, -1.0])[None, :, None] * (width / 2)[:, None, None] * e_s[:, None]
        )
        outer = ends + self.scoop_thickness_m * u_s[:, None]
        reach = (outer @ self._u_c).max(-1) + centre @ self._u_c
        a = self._wall_m - reach
        p_xy = centre + a[:, None] * self._u_c
        z_palm = np.maximum.reduce(
            [np.full(len(X), self._top_m + self.clearance_m), length, np.full(len(X), self._reach_m)]
        )
        return {
            "p_H": np.c_[p_xy, z_palm],
            "plate_xy": p_xy + plate_H,
            "u_s": u_s,
            "e_s": e_s,
        }

    def _plate_points(self, place: dict[str, np.ndarray], X: np.ndarray) -> np.ndarray:
        """The scoop's inner face sampled (P, M, 3) in O."""
        nw, nl = self.plate_grid
        sw = (np.arange(nw) + 0.5) / nw - 0.5
        sl = (np.arange(nl) + 0.5) / nl
        z_palm = place["p_H"][:, 2]
        bottom = np.maximum(z_palm - X[:, 2], 0.0)
        across = sw[None, :, None] * X[:, 3, None, None] * place["e_s"][:, None]  # (P, nw, 2)
        z = bottom[:, None] + sl[None] * (z_palm - bottom)[:, None]  # (P, nl)
        xy = place["plate_xy"][:, None, None] + across[:, :, None]
        xy = np.broadcast_to(xy, (len(X), nw, nl, 2))
        zz = np.broadcast_to(z[:, None, :, None], (len(X), nw, nl, 1))
        return np.concatenate([xy, zz], -1).reshape(len(X), nw * nl, 3)

    def _digits_O(self, X: np.ndarray, p_H: np.ndarray) -> np.ndarray:
        """The digits' samples (P, D, Q, K, 3) in O for each placed hand (a turn about z, then
        the palm's position; written out per component, as einsum is slow on these shapes)."""
        c = np.cos(X[:, 5])[:, None, None, None]
        s = np.sin(X[:, 5])[:, None, None, None]
        hx, hy, hz = (self._digits_H[..., i][None] for i in range(3))
        x = c * hx - s * hy + p_H[:, 0, None, None, None]
        y = s * hx + c * hy + p_H[:, 1, None, None, None]
        z = np.broadcast_to(hz + p_H[:, 2, None, None, None], x.shape)
        return np.stack([x, y, z], -1)

    def _palm_beyond_wall(self, X: np.ndarray, p_H: np.ndarray) -> np.ndarray:
        return palm_reach_m(self.hand, X[:, 5], p_H[:, :2], self._u_c) > self._wall_m + 1e-6

    def evaluate(self, X: np.ndarray) -> dict[str, np.ndarray]:
        """GII, the alignment term, feasibility and the contacts of every row of X (P, 6)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        P = len(X)
        self.evaluations += P
        pl = self.place(X)
        plate = self._plate_points(pl, X)
        u_s3 = np.c_[pl["u_s"], np.zeros(P)]
        cuts = self._body.inside(plate + self.cut_tolerance_m * u_s3[:, None]).any(-1)
        feasible = ~cuts & ~self._palm_beyond_wall(X, pl["p_H"])
        gap = np.einsum("pi,pi->p", pl["plate_xy"], pl["u_s"]) - self._support_m(pl["u_s"])
        slide = np.where((gap >= 0.0) & (gap <= self.max_slide_m), gap, 0.0)
        shift = slide[:, None] * u_s3  # the object moves by this; in O the hand moves back by it
        p_H = pl["p_H"] - shift
        plate = plate - shift[:, None]
        pts = self._digits_O(X, p_H)
        wall = self._wall_m - np.einsum("pi,i->p", shift[:, :2], self._u_c)
        b4 = (slice(None), None, None, None)  # (P,) against (P, D, Q, K)
        centre = pl["plate_xy"] - shift[:, :2]
        rx, ry = pts[..., 0] - centre[:, 0][b4], pts[..., 1] - centre[:, 1][b4]
        along = rx * pl["u_s"][:, 0][b4] + ry * pl["u_s"][:, 1][b4]
        across = np.abs(rx * pl["e_s"][:, 0][b4] + ry * pl["e_s"][:, 1][b4])
        z_lo = np.maximum(pl["p_H"][:, 2] - X[:, 2], 0.0)[b4]
        on_plate = (along > 0.0) & (across <= X[:, 3][b4] / 2) & (pts[..., 2] >= z_lo)
        beyond_wall = pts[..., 0] * self._u_c[0] + pts[..., 1] * self._u_c[1] > wall[b4]
        blocked = (pts[..., 2] < 0.0) | beyond_wall
        closure = first_contacts(pts, self._body, blocked | on_plate)
        touching = self._body.inside(plate - self.touch_depth_m * u_s3[:, None])
        scoop_touch = touching.any(-1) & (gap <= self.max_slide_m)
        n_touch = np.maximum(touching.sum(-1), 1)[:, None]
        scoop_point = (plate * touching[..., None]).sum(1) / n_touch
        contacts = np.concatenate([scoop_point[:, None], closure.points_m], 1)
        valid = np.concatenate([scoop_touch[:, None], closure.touches], 1)
        g = gii_batch(grasp_matrix_batch(contacts, self._centroid, self._radius_m, valid))
        align = alignment_term(X[:, 5], X[:, 4], self.wall_yaw_rad)
        gii = np.where(feasible, g, 0.0)
        return {
            "gii": gii,
            "alignment": align,
            "fitness": np.where(feasible, gii + align - self.size_weight * (X[:, 2] * X[:, 3]) / 0.012, 0.0),
            "feasible": feasible,
            "scoop_contact": scoop_touch & feasible,
            "digit_contacts": closure.touches.sum(-1),
            "contact_points_m": contacts,
            "contact_valid": valid,
        }

    def fitness(self) -> Callable[[np.ndarray], np.ndarray]:
        """Eq. 6.1 for the GA."""
        return lambda X: self.evaluate(X)["fitness"]


def random_wall_yaws_rad(rng: np.random.Generator, n: int) -> np.ndarray:
    """n wall yaws drawn uniformly in [0, 2π) (the thesis's γc)."""
    return np.asarray(rng.uniform(0.0, 2 * math.pi, n))
