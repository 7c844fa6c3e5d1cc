"""The Soft ScoopGripper's pre-grasp optimisation of thesis ch. 3.2 (Eq. 3.2): over
x = [θR, θL, d, γ, α], maximise f_o1 = GII or f_o2 = GII + A_scoop/A_tot.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
from scipy.spatial import ConvexHull

from scoopcell.planners.genetic import GAResult, GASettings, maximise
from scoopcell.planners.grasp_quality import gii_batch, grasp_matrix_batch
from scoopcell.planners.grippers.ssg import SoftScoopGripperGeometry
from scoopcell.planners.hand_closure import ConvexBody
from scoopcell.planners.objects import GraspObject

Objective = Literal["f_o1", "f_o2"]
# Object-frame points (…, 3) → how far (m) each lies in front of the surface the camera saw
# along its ray (> 0 seen through, < 0 hidden behind it; NaN unknown): ``DepthView.clearance_m``.
SeenClearance = Callable[[np.ndarray], np.ndarray]


VARIABLES = ("theta_r_rad", "theta_l_rad", "d_m", "gamma_rad", "alpha_rad")


def _simplex_grid(n: int) -> np.ndarray:
    """Every weight triple (W, 3) on the simplex in steps of 1/n."""
    a, b = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    keep = a + b <= n
    return np.stack([a[keep], b[keep], n - a[keep] - b[keep]], 1) / n


_SIMPLEX_3 = _simplex_grid(20)  # the squeeze test's weights of the scoop's and two fingers' pushes


@dataclass(frozen=True)
class ScoopGraspBounds:
    """Box bounds of x. d from the finger's reach; the dovetails turn up to 120° each way; γ
    and α as the bench takes them on the table (``BenchBounds.table``: the thesis's trials
    allowed γ −60°…150° and α ±20° on their arm; this bench's wrist and cable take ±60° and
    ±0.17 rad)."""

    theta_rad: tuple[float, float] = (math.radians(-120), math.radians(120))
    d_m: tuple[float, float] = (0.0, 0.06)
    gamma_rad: tuple[float, float] = (-math.pi / 3, math.pi / 3)
    alpha_rad: tuple[float, float] = (-0.17, 0.17)

    def arrays(self) -> tuple[np.ndarray, np.ndarray]:
        """(lower, upper) in the order of VARIABLES."""
        lo = [self.theta_rad[0], self.theta_rad[0], self.d_m[0], self.gamma_rad[0], self.alpha_rad[0]]
        hi = [self.theta_rad[1], self.theta_rad[1], self.d_m[1], self.gamma_rad[1], self.alpha_rad[1]]
        return np.asarray(lo), np.asarray(hi)


@dataclass(frozen=True)
class BenchBounds:
    """The bounds the bench plans within, by where the scoop slides: on the table γ ±60°, then
    ±90° where nothing within is feasible (a long object lying along the slide is taken across
    it); on the table toward a wall the object leans on, ±20° (straight at the wall, which
    holds it while the wedge gets under); down a wall ±30°, and the object's centre up to
    15 cm ahead of the scoop's (an object taller than the scoop, standing on the table, is
    taken by its upper part: the palm must pass above it). One set for ``scoopcell plan`` and
    the grasp: the pose ``plan`` prints is the one the bench takes."""

    table: ScoopGraspBounds = ScoopGraspBounds()
    table_wide: ScoopGraspBounds = ScoopGraspBounds(gamma_rad=(-math.pi / 2, math.pi / 2))
    table_at_wall: ScoopGraspBounds = ScoopGraspBounds(gamma_rad=(-math.pi / 9, math.pi / 9))
    wall: ScoopGraspBounds = ScoopGraspBounds(gamma_rad=(-math.pi / 6, math.pi / 6), d_m=(0.0, 0.15))

    def candidates(self, plane: str, at_wall: bool = False) -> tuple[ScoopGraspBounds, ...]:
        """The bounds to try in turn for a slide on ``plane`` (``table`` or ``wall``)."""
        if plane == "wall":
            return (self.wall,)
        return (self.table_at_wall if at_wall else self.table, self.table_wide)


def _rot_x(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([o, z, z], -1), np.stack([z, c, -s], -1), np.stack([z, s, c], -1)], -2)


def _rot_z(a: np.ndarray) -> np.ndarray:
    c, s = np.cos(a), np.sin(a)
    o, z = np.ones_like(a), np.zeros_like(a)
    return np.stack([np.stack([c, -s, z], -1), np.stack([s, c, z], -1), np.stack([z, z, o], -1)], -2)


def _rodrigues(axis: np.ndarray, angle: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Rotate v about unit ``axis`` by ``angle`` (broadcast over leading dims)."""
    c, s = np.cos(angle)[..., None], np.sin(angle)[..., None]
    return np.asarray(v * c + np.cross(axis, v) * s + axis * (axis * v).sum(-1, keepdims=True) * (1 - c))


def _foot_polygon(
    vertices: np.ndarray, height_m: float, step_m: float = 0.002
) -> tuple[np.ndarray, np.ndarray]:
    """The object's foot on the plane — the 2D hull of its vertices within ``height_m`` of
    its lowest point: its outline sampled every ``step_m`` (K, 2) and its half-planes
    (a x + b y + c ≤ 0 inside). Feet thinner than 5 mm (a sphere's point, a cylinder's line)
    are widened by 2.5 mm all round."""
    z = vertices[:, 2]
    xy = vertices[z <= z.min() + height_m, :2]
    if len(xy) < 3 or np.ptp(xy, axis=0).min() < 0.005:
        a = np.arange(12) * np.pi / 6
        xy = (xy[:, None] + 0.0025 * np.stack([np.cos(a), np.sin(a)], 1)).reshape(-1, 2)
    hull = ConvexHull(xy)
    corners = xy[hull.vertices]
    outline = []
    for a, b in zip(corners, np.roll(corners, -1, 0), strict=True):
        n = max(int(np.ceil(np.linalg.norm(b - a) / step_m)), 1)
        outline.append(a + (b - a) * (np.arange(n) / n)[:, None])
    return np.vstack(outline), hull.equations


@dataclass
class ScoopGraspModel:
    """The vectorised grasp evaluation of one object (see the module doc)."""

    obj: GraspObject
    geometry: SoftScoopGripperGeometry = field(default_factory=SoftScoopGripperGeometry)
    # Whether the object must be able to rest on the scoop (its centre of mass over the part
    # of its foot the scoop carries): on the table, where the scoop lifts it; not down a wall,
    # where the object stands on the table and the fingers press it against the scoop.
    carried_on_scoop: bool = True
    # Whether the fingers, straight, must be clear of the object where the slide ends: down a
    # wall they slide extended at the palm's height, and land on an object that stands out
    # from the wall further than that (the slide stops there, the scoop not yet beside it). On
    # the table an object taller than them is slid under curled fingers.
    fingers_clear_on_slide: bool = False
    # Whether the object stands on a floor ahead of the slide (down a wall: the table), which
    # the hand cannot pass: the scoop's corners and the straight fingertips stay within
    # ``floor_tolerance_m`` of the object's farthest point along the slide. Without it the GA
    # plans the scoop's centre level with a mug's (d = 0) that the table holds 2 cm higher,
    # where one finger misses.
    floor_ahead: bool = False
    floor_tolerance_m: float = 0.003
    # What the camera saw (``SeenClearance``): the hull fills a bowl's cavity, where fingers go
    # in. Where the camera saw through the hull (by ``free_margin_m``) is free; a finger meets
    # the object at a seen surface or at the hull's faces (``surface_band_m`` deep), not in
    # the hidden depths of the hull (a cavity's part behind its near rim). None: the hull.
    seen_clearance: SeenClearance | None = None
    free_margin_m: float = 0.003
    surface_band_m: float = 0.01
    # Whether the fingers and the scoop must squeeze the object between them: down a wall the
    # table goes at the lift and nothing else holds it. The pushes (the scoop's along its
    # normal, each finger's into the face it meets: ``_squeezes``) must cancel to within what
    # friction ``squeeze_friction`` takes up. Fingers flexed sideways inside a bowl, both a
    # little away from the scoop, push it off the scoop when lifted.
    squeeze_balanced: bool = False
    squeeze_friction: float = 0.3

    def __post_init__(self) -> None:
        hull = self.obj.mesh.convex_hull
        self._body = ConvexBody.of(hull)  # the hull's planes (coplanar triangles: one plane)
        self._centroid = np.asarray(hull.centroid)
        self._radius_m = float(np.max(np.linalg.norm(hull.vertices - self._centroid, axis=1)))
        shadow = ConvexHull(hull.vertices[:, :2])
        self._shadow = shadow.equations  # a x + b y + c ≤ 0 inside
        g = self.geometry
        nx, ny = g.scoop_grid
        xs = (np.arange(nx) + 0.5) / nx * g.scoop_length_m - g.scoop_length_m / 2
        ys = (np.arange(ny) + 0.5) / ny * g.scoop_width_m - g.scoop_width_m / 2
        self._grid = np.stack(np.meshgrid(xs, ys, indexing="ij"), -1).reshape(-1, 2)
        self._foot_outline, self._foot_eq = _foot_polygon(hull.vertices, g.foot_height_m)
        self._floor_x_m = float(hull.vertices[:, 0].max())
        self.evaluations = 0

    # -- pieces ---------------------------------------------------------------------------
    def finger_points(self, X: np.ndarray) -> np.ndarray:
        """Phalanx sample points (P, 2 fingers, Q flex steps, K points, 3) in S."""
        g = self.geometry
        P = len(X)
        q = np.linspace(0.0, g.max_flex_rad, g.flex_steps)
        theta = np.stack([X[:, 0], X[:, 1]], 1)  # right (+y), left (−y)
        side = np.array([1.0, -1.0])
        axis0 = np.array([0.0, 1.0, 0.0])
        # Flexion axis: ŷ turned by θ about the finger's own axis x̂, then the hand's roll α.
        R_theta = _rot_x(theta)  # (P, 2, 3, 3)
        R_alpha = _rot_x(X[:, 4])[:, None]  # (P, 1, 3, 3)
        axis = np.einsum("pfij,j->pfi", R_alpha @ R_theta, axis0)
        base = np.stack(
            [np.full(2, -g.scoop_length_m / 2), side * g.finger_offset_m, np.full(2, g.palm_height_m)], 1
        )
        base = np.einsum("pfij,fj->pfi", np.broadcast_to(R_alpha, (P, 2, 3, 3)), base)
        x_hat = np.einsum("pfij,j->pfi", np.broadcast_to(R_alpha, (P, 2, 3, 3)), np.array([1.0, 0.0, 0.0]))
        t = np.linspace(0.0, 1.0, g.points_per_phalanx + 1)[1:]
        pts = []
        joint = np.broadcast_to(base[:, :, None], (P, 2, g.flex_steps, 3))
        for k, length in enumerate(g.phalanx_lengths_m, start=1):
            angle = np.broadcast_to(k * q, (P, 2, g.flex_steps))
            d = _rodrigues(axis[:, :, None], angle, x_hat[:, :, None])
            nxt = joint + length * d
            pts.append(joint[..., None, :] + t[:, None] * (nxt - joint)[..., None, :])
            joint = nxt
        return np.concatenate(pts, axis=-2)

    def to_object(self, X: np.ndarray, p: np.ndarray) -> np.ndarray:
        """Points of S (P, …, 3) in the object frame of each individual."""
        R = _rot_z(X[:, 3])  # object turned by γ about z
        shape = p.shape
        flat = p.reshape(len(X), -1, 3) - np.stack([X[:, 2], np.zeros(len(X)), np.zeros(len(X))], 1)[:, None]
        return np.asarray(np.einsum("pji,pkj->pki", R, flat).reshape(shape))  # Rᵀ (p − c)

    def evaluate(self, X: np.ndarray) -> dict[str, np.ndarray]:
        """GII, A_scoop/A_tot and feasibility of every row of X (P, 5)."""
        X = np.atleast_2d(np.asarray(X, dtype=float))
        P = len(X)
        self.evaluations += P
        g = self.geometry
        pts_S = self.finger_points(X)
        pts_O = self.to_object(X, pts_S)
        inside = self._meets(pts_O)  # (P, 2, Q, K)
        below = pts_S[..., 2] < 0.0  # a phalanx that reaches the scoop first stops there
        hit_q = inside.any(-1)  # (P, 2, Q)
        blocked = below.any(-1)
        first_hit = np.where(hit_q.any(-1), hit_q.argmax(-1), g.flex_steps)
        first_block = np.where(blocked.any(-1), blocked.argmax(-1), g.flex_steps)
        touches = first_hit < np.minimum(first_block, g.flex_steps)  # (P, 2)
        qi = np.minimum(first_hit, g.flex_steps - 1)
        pi, fi = np.meshgrid(np.arange(P), np.arange(2), indexing="ij")
        ins_at = inside[pi, fi, qi]  # (P, 2, K)
        ki = ins_at.argmax(-1)
        contact_O = pts_O[pi, fi, qi, ki]  # (P, 2, 3)
        normal_O = self._body.inward_normal(contact_O)  # of the facet closest to the surface
        # The scoop: one contact under the centre, normal +z (into the object).
        scoop_c = np.broadcast_to(np.array([0.0, 0.0, 0.0]), (P, 1, 3))
        scoop_n = np.broadcast_to(np.array([0.0, 0.0, 1.0]), (P, 1, 3))
        contacts = np.concatenate([scoop_c, contact_O], 1)
        normals = np.concatenate([scoop_n, normal_O], 1)
        valid = np.concatenate([np.ones((P, 1), bool), touches], 1)
        Gs = grasp_matrix_batch(contacts, self._centroid, self._radius_m, valid)
        g_ii = gii_batch(Gs)
        # The object's shadow on the scoop grid.
        grid_O = self.to_object(
            X, np.broadcast_to(np.c_[self._grid, np.zeros(len(self._grid))], (P, len(self._grid), 3))
        )
        a, b, c = self._shadow[:, 0], self._shadow[:, 1], self._shadow[:, 2]
        covered = np.all(grid_O[..., :1] * a + grid_O[..., 1:2] * b + c <= 0.0, axis=-1)
        area_ratio = covered.mean(-1)
        # The object must not cut into the palm (x = −L/2, up to the palm's height).
        verts = self.obj.mesh.convex_hull.vertices
        verts_S = (
            np.einsum("pij,kj->pki", _rot_z(X[:, 3]), verts)
            + np.stack([X[:, 2], np.zeros(P), np.zeros(P)], 1)[:, None]
        )
        feasible = (
            (verts_S[..., 0].min(-1) >= -g.scoop_length_m / 2)
            & self._tip_first(X)
            & (self._rests_on_scoop(X, grid_O) if self.carried_on_scoop else self._foot_on_scoop(X))
            & (self._fingers_clear(pts_O) if self.fingers_clear_on_slide else True)
            & (self._above_floor(X, pts_O) if self.floor_ahead else True)
        )
        n_contacts = valid.sum(1)
        ok = feasible & (n_contacts >= 2)
        if self.squeeze_balanced:
            ok &= self._squeezes(pts_O, qi, ki, touches)
        return {
            "gii": np.where(ok, g_ii, 0.0),
            "area_ratio": np.where(feasible, area_ratio, 0.0),
            "feasible": feasible,
            "contacts": n_contacts,
            "contact_points_m": contacts,  # object frame; row 0 the scoop
            "contact_normals": normals,  # inward (a hard-finger G uses the points only)
            "contact_valid": valid,
        }

    def _squeezes(self, pts_O: np.ndarray, qi: np.ndarray, ki: np.ndarray, touches: np.ndarray) -> np.ndarray:
        """Whether the pushes at the contacts balance (see ``squeeze_balanced``): some convex
        combination of the unit pushes has a norm within μ/√(1+μ²). The scoop pushes along
        +z; a finger that came from outside the hull along the inward normal of the hull's
        face it met; one that was inside the hull (in the space the camera saw through, or
        touching as it starts) along its contact point's motion from flex step ``qi`` on."""
        P, Q = len(pts_O), pts_O.shape[2]
        pi, fi = np.meshgrid(np.arange(P), np.arange(2), indexing="ij")
        q0 = np.minimum(qi, Q - 2)
        at, nxt, prev = (
            pts_O[pi, fi, q0, ki],
            pts_O[pi, fi, q0 + 1, ki],
            pts_O[pi, fi, np.maximum(qi - 1, 0), ki],
        )
        motion = nxt - at
        motion /= np.maximum(np.linalg.norm(motion, axis=-1, keepdims=True), 1e-12)
        from_outside = (qi > 0) & ~self._body.inside(prev)
        push = np.where(from_outside[..., None], self._body.inward_normal(pts_O[pi, fi, qi, ki]), motion)
        pushes = np.concatenate(
            [np.broadcast_to([0.0, 0.0, 1.0], (P, 1, 3)), push], 1
        )  # object frame: z = S's z
        w = _SIMPLEX_3
        usable = np.concatenate([np.ones((P, 1), bool), touches], 1)  # (P, 3)
        allowed = np.all((w[None] == 0.0) | usable[:, None], axis=-1)  # (P, W)
        residual = np.linalg.norm(np.einsum("wc,pcj->pwj", w, pushes), axis=-1)
        mu = self.squeeze_friction
        return np.asarray(np.where(allowed, residual, np.inf).min(-1) <= mu / math.sqrt(1 + mu * mu))

    def _meets(self, pts_O: np.ndarray) -> np.ndarray:
        """Whether a finger at each point (…, 3, object frame) touches the object: inside its
        hull and, with ``seen_clearance``, neither where the camera saw through nor deeper than
        ``surface_band_m`` inside the hull away from any seen surface."""
        inside = self._body.inside(pts_O)
        if self.seen_clearance is None:
            return inside
        margin, band = self.free_margin_m, self.surface_band_m
        c = np.full(inside.shape, -np.inf)  # only the points inside the hull are asked
        c[inside] = np.nan_to_num(self.seen_clearance(pts_O[inside]), nan=-np.inf)
        seen_surface = (c >= -band) & (c <= margin)
        hidden = inside & (c < -band)  # behind what was seen: the hull's own faces only
        deep = np.zeros_like(inside)
        deep[hidden] = self._body.within(pts_O[hidden], -band)
        return np.asarray(seen_surface | (hidden & ~deep))

    def _fingers_clear(self, pts_O: np.ndarray) -> np.ndarray:
        """Whether both straight fingers (flex step 0 of ``pts_O``, object frame) stay half a
        phalanx's thickness clear of the object's hull."""
        straight = pts_O[:, :, 0]  # (P, 2, K, 3)
        half_m = self.geometry.finger_width_m / 2
        clash = self._body.within(straight, half_m)
        if self.seen_clearance is not None:  # unknown is not free: the fingers go round it
            clash &= ~(np.nan_to_num(self.seen_clearance(straight), nan=-np.inf) > half_m)
        return np.asarray(~clash.any(axis=(1, 2)))

    def _above_floor(self, X: np.ndarray, pts_O: np.ndarray) -> np.ndarray:
        """Whether the scoop's four corners and the straight fingers (flex step 0 of
        ``pts_O``, object frame) stay short of the floor the object stands on, the plane
        x = the hull's largest x in the object frame (``floor_tolerance_m`` to spare: the
        tips press into it)."""
        g = self.geometry
        half_l, half_w = g.scoop_length_m / 2, g.scoop_width_m / 2
        corners = np.array([[sx * half_l, sy * half_w, 0.0] for sx in (-1, 1) for sy in (-1, 1)])
        corners_O = self.to_object(X, np.broadcast_to(corners, (len(X), 4, 3)))
        reach = np.maximum(corners_O[..., 0].max(-1), pts_O[:, :, 0, :, 0].max(axis=(1, 2)))
        return np.asarray(reach <= self._floor_x_m + self.floor_tolerance_m)

    def _foot_on_scoop(self, X: np.ndarray) -> np.ndarray:
        """Whether some of the object's foot lies on the scoop (S, x-y): where the object does
        not rest on it, it must at least touch it. Down a wall, a funnel on its rim touches the
        wall only at its rim's foot; a plan with the scoop above that presses on nothing."""
        foot = self._foot_in_S(X)
        g = self.geometry
        on = (np.abs(foot[..., 0]) <= g.scoop_length_m / 2) & (np.abs(foot[..., 1]) <= g.scoop_width_m / 2)
        return np.asarray(on.any(-1))

    def _foot_in_S(self, X: np.ndarray) -> np.ndarray:
        """The foot outline's points (P, K, 2) in S for every individual."""
        R = _rot_z(X[:, 3])[:, :2, :2]
        return np.asarray(
            np.einsum("pij,kj->pki", R, self._foot_outline) + np.c_[X[:, 2], np.zeros(len(X))][:, None]
        )

    def _tip_first(self, X: np.ndarray) -> np.ndarray:
        """Whether the advancing scoop (moving along +x in S) meets the object's foot with
        its wedge tip, not its blunt side edge: the foot's first point along x inside the
        scoop's width is no more than ``tip_first_tolerance_m`` behind its first point
        overall. A long object crossed obliquely is met by a corner and pushed aside."""
        g = self.geometry
        foot = self._foot_in_S(X)
        x, y = foot[..., 0], foot[..., 1]
        in_band = np.abs(y) <= g.scoop_width_m / 2 - g.edge_margin_m
        first_band = np.where(in_band, x, np.inf).min(-1)
        return np.asarray(first_band <= x.min(-1) + g.tip_first_tolerance_m)

    def _rests_on_scoop(self, X: np.ndarray, grid_O: np.ndarray) -> np.ndarray:
        """Whether the object, once on the scoop, can rest there: its centre of mass lies
        ``support_margin_m`` (at most a quarter of the box) inside the box of the scoop's grid
        points under its foot (S, x-y). A long object taken end-on overhangs the tip with its centre beyond it and
        tips off."""
        eq = self._foot_eq
        under = np.all(grid_O[..., :1] * eq[:, 0] + grid_O[..., 1:2] * eq[:, 1] + eq[:, 2] <= 0.0, axis=-1)
        pts = np.broadcast_to(self._grid, (len(X), *self._grid.shape))
        lo = np.where(under[..., None], pts, np.inf).min(1)
        hi = np.where(under[..., None], pts, -np.inf).max(1)
        com = (
            np.einsum("pij,j->pi", _rot_z(X[:, 3]), self._centroid)[:, :2] + np.c_[X[:, 2], np.zeros(len(X))]
        )
        some = under.any(-1)  # no grid point under the foot: it cannot rest there
        lo, hi = np.where(some[:, None], lo, 0.0), np.where(some[:, None], hi, 0.0)
        m = np.minimum(self.geometry.support_margin_m, 0.25 * (hi - lo))  # a narrow foot: a quarter of it
        return np.asarray(some & np.all((com >= lo + m) & (com <= hi - m), axis=1))

    def fitness(self, objective: Objective) -> Callable[[np.ndarray], np.ndarray]:
        """The GA's fitness for ``objective``."""

        def f(X: np.ndarray) -> np.ndarray:
            e = self.evaluate(X)
            return (
                e["gii"] if objective == "f_o1" else np.where(e["feasible"], e["gii"] + e["area_ratio"], 0.0)
            )

        return f


@dataclass(frozen=True)
class ScoopGraspPlan:
    """x* of one optimisation, with what it scores and what it cost."""

    object: str
    plane: str
    objective: str
    x: dict[str, float]
    fitness: float
    gii: float
    area_ratio: float
    generations: int
    evaluations: int
    time_s: float


def plan_scoop_grasp(
    obj: GraspObject,
    objective: Objective = "f_o2",
    plane: str = "table",
    seed: int = 0,
    geometry: SoftScoopGripperGeometry | None = None,
    bounds: ScoopGraspBounds | None = None,
    settings: GASettings | None = None,
    seen_clearance: SeenClearance | None = None,
) -> ScoopGraspPlan:
    """Run the GA for one object on one sliding plane within ``bounds`` (default: the bench's
    table bounds). The model is in the plane's frame, so the table and a wall differ only in
    the bounds and in how the plan is executed. ``seen_clearance``: what the camera saw of the
    object (``ScoopGraspModel.seen_clearance``), used down a wall, where the straight fingers
    must pass beside the object or into it (a bowl); on the table the fingers come down on the
    object from above and the hull serves (carved there too, Exp. 1 went from 104 to 100/110
    and the table toward a wall from 86 to 85/99: not kept)."""
    t0 = time.perf_counter()
    model = ScoopGraspModel(
        obj,
        geometry or SoftScoopGripperGeometry(),
        carried_on_scoop=plane != "wall",
        fingers_clear_on_slide=plane == "wall",
        floor_ahead=plane == "wall",
        squeeze_balanced=plane == "wall",
        seen_clearance=seen_clearance if plane == "wall" else None,
    )
    lo, hi = (bounds or ScoopGraspBounds()).arrays()
    result: GAResult = maximise(model.fitness(objective), lo, hi, seed=seed, settings=settings)
    e = model.evaluate(result.x[None])
    return ScoopGraspPlan(
        object=obj.name,
        plane=plane,
        objective=objective,
        x={k: round(float(v), 6) for k, v in zip(VARIABLES, result.x, strict=True)},
        fitness=round(result.fitness, 6),
        gii=round(float(e["gii"][0]), 6),
        area_ratio=round(float(e["area_ratio"][0]), 6),
        generations=result.generations,
        evaluations=model.evaluations,
        time_s=round(time.perf_counter() - t0, 4),
    )


def plan_on_bench(
    obj: GraspObject,
    objective: Objective = "f_o2",
    plane: str = "table",
    at_wall: bool = False,
    seed: int = 0,
    geometry: SoftScoopGripperGeometry | None = None,
    bounds: BenchBounds | None = None,
    settings: GASettings | None = None,
    seen_clearance: SeenClearance | None = None,
) -> ScoopGraspPlan:
    """The plan the bench executes: the GA within each of ``bounds.candidates(plane,
    at_wall)`` in turn until one gives a feasible plan (the last one's plan otherwise, with
    fitness 0)."""
    plan: ScoopGraspPlan | None = None
    for b in (bounds or BenchBounds()).candidates(plane, at_wall):
        plan = plan_scoop_grasp(obj, objective, plane, seed, geometry, b, settings, seen_clearance)
        if plan.fitness > 0.0:
            break
    assert plan is not None
    return plan
