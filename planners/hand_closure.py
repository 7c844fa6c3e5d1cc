"""The quasi-static closure of an underactuated hand on a convex object (SynGrasp's view of a
grasp, thesis ch. 3.2 and 6.2.2): every digit is a chain of rigid phalanges whose flexion
joints follow one synergy (joint j at ``ratio_j · q``), swept from open (q = 0) to closed
(q = ``max_flex_rad``); a digit stops at its first contact with the object, or where it first
meets an obstacle (the table, a wall, a scoop plate), and then has no contact.

Frames: the digits are given in the hand frame H; ``digit_points`` samples them in H once (the
hand's shape does not depend on where it is), and ``first_contacts`` takes those samples
already moved into the object frame for every candidate pose. Units: m and rad.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import trimesh


@dataclass(frozen=True)
class DigitChain:
    """One digit in H: its base (m), the unit direction of its extended first phalanx, the unit
    flexion axis (right-handed: positive flexion turns the digit about it), the phalanx
    lengths (m, base first) and each joint's share of the synergy."""

    base_m: tuple[float, float, float]
    open_direction: tuple[float, float, float]
    flex_axis: tuple[float, float, float]
    phalanx_lengths_m: tuple[float, ...]
    joint_ratios: tuple[float, ...]
    max_flex_rad: float

    def __post_init__(self) -> None:
        if len(self.phalanx_lengths_m) != len(self.joint_ratios):
            raise ValueError("a digit needs one synergy ratio per phalanx")

    @property
    def leans_in(self) -> bool:
        """Whether the open digit leans toward the way it flexes: pressed from below (coming
        down on an object) it folds that way onto it, where one leaning out is pushed against
        its extension stop and holds the hand up."""
        d, a = np.asarray(self.open_direction, dtype=float), np.asarray(self.flex_axis, dtype=float)
        return float(np.dot(np.cross(a, d), np.array([0.0, 0.0, 1.0]))) > 0.0


def _rodrigues(axis: np.ndarray, angle: np.ndarray, v: np.ndarray) -> np.ndarray:
    """v (3,) turned about the unit ``axis`` (3,) by each ``angle`` (Q,): (Q, 3)."""
    c, s = np.cos(angle)[:, None], np.sin(angle)[:, None]
    return np.asarray(v * c + np.cross(axis, v) * s + axis * float(axis @ v) * (1 - c))


def digit_points(digits: list[DigitChain], flex_steps: int = 40, points_per_phalanx: int = 4) -> np.ndarray:
    """Sample points along every phalanx at every synergy step, in H: (D, Q, K, 3), K points
    per digit ordered base to tip. Digits with fewer phalanges repeat their tip."""
    n_pts = max(len(d.phalanx_lengths_m) for d in digits) * points_per_phalanx
    out = np.empty((len(digits), flex_steps, n_pts, 3))
    t = np.linspace(0.0, 1.0, points_per_phalanx + 1)[1:]
    for i, d in enumerate(digits):
        q = np.linspace(0.0, d.max_flex_rad, flex_steps)
        axis = np.asarray(d.flex_axis, dtype=float)
        axis /= np.linalg.norm(axis)
        direction0 = np.asarray(d.open_direction, dtype=float)
        direction0 /= np.linalg.norm(direction0)
        joint = np.broadcast_to(np.asarray(d.base_m, dtype=float), (flex_steps, 3))
        angle = np.zeros(flex_steps)
        pts = []
        for length, ratio in zip(d.phalanx_lengths_m, d.joint_ratios, strict=True):
            angle = angle + ratio * q
            nxt = joint + length * _rodrigues(axis, angle, direction0)
            pts.append(joint[:, None, :] + t[None, :, None] * (nxt - joint)[:, None, :])
            joint = nxt
        sampled = np.concatenate(pts, axis=1)
        if sampled.shape[1] < n_pts:
            sampled = np.concatenate([sampled, np.repeat(sampled[:, -1:], n_pts - sampled.shape[1], 1)], 1)
        out[i] = sampled
    return out


def _farthest_points(points: np.ndarray, k: int) -> np.ndarray:
    """k of ``points`` spread by farthest-point sampling, from the highest one (deterministic)."""
    chosen = [int(np.argmax(points[:, 2]))]
    dist = np.linalg.norm(points - points[chosen[0]], axis=1)
    for _ in range(k - 1):
        chosen.append(int(np.argmax(dist)))
        dist = np.minimum(dist, np.linalg.norm(points - points[chosen[-1]], axis=1))
    return points[chosen]


@dataclass
class ConvexBody:
    """An object's convex hull as half-spaces (outward normals ``A``, offsets ``b``: inside
    where A p ≤ b), in its own frame (m)."""

    A: np.ndarray
    b: np.ndarray
    lower_m: np.ndarray
    upper_m: np.ndarray

    @classmethod
    def of(cls, mesh: trimesh.Trimesh, max_vertices: int | None = None) -> ConvexBody:
        """The hull of ``mesh`` (coplanar facets merged into one plane); with ``max_vertices``,
        the facet normals of the hull of that many of its vertices (farthest-point sampling),
        each plane pushed out to touch the full hull: a polytope that contains the object and
        fits it closely (a sphere's 320 planes become ~116, at most 3 % of its radius outside
        it; the test of a point against the planes is the quasi-static model's main cost)."""
        hull = mesh.convex_hull
        verts = np.asarray(hull.vertices)
        coarse = hull
        if max_vertices is not None and len(verts) > max_vertices:
            coarse = trimesh.convex.convex_hull(_farthest_points(verts, max_vertices))
        normals = np.unique(np.round(np.asarray(coarse.face_normals), 6), axis=0)
        offsets = (verts @ normals.T).max(axis=0)  # each plane touching the full hull
        lo, hi = np.asarray(hull.bounds)
        return cls(normals, offsets, lo, hi)

    def inside(self, pts: np.ndarray) -> np.ndarray:
        """Whether each point (…, 3) is inside; its bounding box first, the planes in blocks."""
        flat = pts.reshape(-1, 3)
        near = np.flatnonzero(np.all((flat >= self.lower_m) & (flat <= self.upper_m), axis=1))
        inside = np.zeros(len(flat), dtype=bool)
        for k in range(0, len(near), 8192):
            idx = near[k : k + 8192]
            inside[idx] = (flat[idx] @ self.A.T - self.b).max(axis=1) <= 0.0
        return inside.reshape(pts.shape[:-1])

    def within(self, pts: np.ndarray, margin_m: float) -> np.ndarray:
        """Whether each point (…, 3) is inside the hull grown by ``margin_m`` (every plane
        pushed out by it: a point that close to a face, or a little farther off an edge)."""
        return np.asarray((pts @ self.A.T - self.b).max(axis=-1) <= margin_m)

    def inward_normal(self, pts: np.ndarray) -> np.ndarray:
        """The inward normal of the facet nearest each point (…, 3) inside the hull."""
        depth = pts @ self.A.T - self.b
        return np.asarray(-self.A[depth.argmax(-1)])


@dataclass(frozen=True)
class Closure:
    """Each digit's contact for every pose: ``touches`` (P, D), the contact point and inward
    normal in the object frame (P, D, 3); a digit that does not touch has zeros there."""

    touches: np.ndarray
    points_m: np.ndarray
    normals: np.ndarray


def first_contacts(pts_O: np.ndarray, body: ConvexBody, blocked: np.ndarray) -> Closure:
    """Close every digit: ``pts_O`` (P, D, Q, K, 3) the digit samples in the object frame for P
    poses, ``blocked`` (P, D, Q, K) where a sample is inside an obstacle. A digit touches at
    its first synergy step with a sample in the object, unless an obstacle stopped it at an
    earlier (or the same) step; the contact is that step's first sample inside."""
    P, D, Q, _, _ = pts_O.shape
    inside = body.inside(pts_O)
    hit_q = inside.any(-1)
    block_q = blocked.any(-1)
    first_hit = np.where(hit_q.any(-1), hit_q.argmax(-1), Q)
    first_block = np.where(block_q.any(-1), block_q.argmax(-1), Q)
    touches = first_hit < first_block
    qi = np.minimum(first_hit, Q - 1)
    pi, di = np.meshgrid(np.arange(P), np.arange(D), indexing="ij")
    ki = inside[pi, di, qi].argmax(-1)
    points = pts_O[pi, di, qi, ki]
    normals = body.inward_normal(points)
    mask = touches[..., None]
    return Closure(touches, np.where(mask, points, 0.0), np.where(mask, normals, 0.0))


@dataclass(frozen=True)
class TopGraspHand:
    """A hand as a top grasp sees it, in H (origin at the centre of the palm's underside, z up,
    the hand turned about z only): its digits, hanging down when open; the palm's footprint
    (x from ``palm_x_m[0]`` to ``palm_x_m[1]``, |y| ≤ ``palm_half_width_m``); a scoop hangs at
    +x, the side the digits close toward."""

    name: str
    digits: tuple[DigitChain, ...]
    palm_x_m: tuple[float, float]
    palm_half_width_m: float

    def open_reach_m(self) -> float:
        """How far below the palm the open digits reach (m)."""
        pts = digit_points(list(self.digits), flex_steps=2)
        return float(-pts[:, 0, :, 2].min())
