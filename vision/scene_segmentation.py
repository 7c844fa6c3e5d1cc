"""Scene segmentation for the scoop grasp (thesis ch. 3.2.3): from a point cloud (world frame,
m) find the planes by RANSAC (a table, walls, box sides), the object's cluster among what is
left, its mesh (convex hull), and the plane the scoop should slide on.

RANSAC is vectorised: all hypotheses of a round are scored against all points in one matrix
product. The object is the largest Euclidean cluster (a k-d tree's neighbour graph and its
connected components). A plane is *touched* when enough of the object's points lie within
``touch_m`` of it; a flat patch smaller than ``min_plane_extent_m`` across is a side of the
object, not a plane of the scene. The choice of plane: named by the operator (``table`` = the most horizontal
touched plane, ``wall`` = the most vertical one), or ``auto`` — among the touched planes, the
one whose scoop-grasp plan scores higher (the thesis left automatic choice as future work).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Literal

import numpy as np
import trimesh
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components
from scipy.spatial import cKDTree

PlaneChoice = Literal["table", "wall", "auto"]


@dataclass(frozen=True)
class Plane:
    """n·p = offset, unit normal n (pointing up for a table, into the room for a wall)."""

    normal: np.ndarray
    offset_m: float
    inliers: int

    @property
    def tilt_rad(self) -> float:
        """Angle between the normal and the world's z axis."""
        return float(np.arccos(np.clip(abs(self.normal[2]), 0.0, 1.0)))

    @property
    def kind(self) -> str:
        """``table`` (horizontal within 20°), ``wall`` (vertical within 20°) or ``inclined``."""
        t = np.degrees(self.tilt_rad)
        return "table" if t < 20 else "wall" if t > 70 else "inclined"

    def distance_m(self, points: np.ndarray) -> np.ndarray:
        """Signed distances of points to the plane."""
        return np.asarray(points @ self.normal - self.offset_m)


@dataclass
class Scene:
    """Planes, the object's points and mesh, and which planes the object touches."""

    planes: list[Plane]
    object_points: np.ndarray
    object_mesh: trimesh.Trimesh
    touched: list[int] = field(default_factory=list)


def ransac_plane(
    points: np.ndarray, threshold_m: float, rng: np.random.Generator, hypotheses: int = 256
) -> tuple[np.ndarray, float, np.ndarray]:
    """The plane with most inliers among ``hypotheses`` random triples: (normal, offset, mask)."""
    idx = rng.integers(0, len(points), size=(hypotheses, 3))
    a, b, c = points[idx[:, 0]], points[idx[:, 1]], points[idx[:, 2]]
    n = np.cross(b - a, c - a)
    norm = np.linalg.norm(n, axis=1)
    good = norm > 1e-9
    n, a = n[good] / norm[good, None], a[good]
    d = np.einsum("ij,ij->i", n, a)
    counts = (np.abs(points @ n.T - d) < threshold_m).sum(0)
    best = int(np.argmax(counts))
    mask = np.abs(points @ n[best] - d[best]) < threshold_m
    # Refine on the inliers: the least-squares plane through them (SVD).
    inl = points[mask]
    centre = inl.mean(0)
    normal = np.linalg.svd(inl - centre, full_matrices=False)[2][-1]
    offset = float(normal @ centre)
    mask = np.abs(points @ normal - offset) < threshold_m
    return normal, offset, mask


def _extent_m(points: np.ndarray, normal: np.ndarray) -> float:
    """The smaller of a planar patch's two in-plane extents (along its principal axes), from
    the 5th to the 95th percentile: a few stray inliers (a line of table points where an
    object's vertical side meets it) do not make a tall object's side a wall."""
    flat = points - points.mean(0)
    flat -= np.outer(flat @ normal, normal)
    axes = np.linalg.svd(flat, full_matrices=False)[2][:2]
    lo, hi = np.percentile(flat @ axes.T, [5.0, 95.0], axis=0)
    return float(np.min(hi - lo))


def largest_cluster(points: np.ndarray, radius_m: float) -> np.ndarray:
    """Mask of the largest Euclidean cluster (points within ``radius_m`` chain together)."""
    if len(points) == 0:
        return np.zeros(0, bool)
    pairs = cKDTree(points).query_pairs(radius_m, output_type="ndarray")
    graph = coo_matrix((np.ones(len(pairs)), (pairs[:, 0], pairs[:, 1])), shape=(len(points),) * 2)
    _, labels = connected_components(graph, directed=False)
    return np.asarray(labels == np.bincount(labels).argmax())


def segment_scene(
    points: np.ndarray,
    seed: int = 0,
    plane_threshold_m: float = 0.004,
    min_plane_points: int = 400,
    max_planes: int = 4,
    cluster_radius_m: float = 0.012,
    touch_m: float = 0.008,
    touch_min_points: int = 15,
    min_plane_extent_m: float = 0.15,
    support_gap_m: float = 0.03,
    wall_gap_m: float = 0.02,
) -> Scene:
    """Planes, then the object cluster, its hull and the planes it touches (see module doc).
    A horizontal plane under the object whose gap to the object's lowest seen point is below
    ``support_gap_m`` counts as touched: what it rests on, hidden from the camera by the
    object itself (a sphere's contact is never in view); any other plane within
    ``wall_gap_m`` of the object does too (a wall behind an apple)."""
    rng = np.random.default_rng(seed)
    rest = np.asarray(points, dtype=float)
    planes: list[Plane] = []
    centroid_all = rest.mean(0)
    while len(planes) < max_planes and len(rest) >= min_plane_points:
        normal, offset, mask = ransac_plane(rest, plane_threshold_m, rng)
        if mask.sum() < min_plane_points or _extent_m(rest[mask], normal) < min_plane_extent_m:
            break  # the biggest flat patch left is no table or wall: a side of the object
        # Orient the normal toward the rest of the scene (up from a table, out of a wall).
        if (centroid_all @ normal - offset) < 0:
            normal, offset = -normal, -offset
        planes.append(Plane(normal, offset, int(mask.sum())))
        rest = rest[~mask]
    if len(rest) < 4:
        raise ValueError("nothing left above the planes: no object in the cloud")
    obj = rest[largest_cluster(rest, cluster_radius_m)]
    mesh = trimesh.convex.convex_hull(obj)
    touched = [
        i for i, p in enumerate(planes) if (np.abs(p.distance_m(obj)) < touch_m).sum() >= touch_min_points
    ]
    for i, p in enumerate(planes):
        # What the object leans on may be hidden by the object itself: a plane under it (a
        # bowl shows its rim only), or a wall behind a round object, counts when near enough.
        gap = float(np.min(p.distance_m(obj))) if len(obj) else np.inf
        limit = support_gap_m if (p.kind == "table" and p.normal[2] > 0) else wall_gap_m
        if i not in touched and -plane_threshold_m <= gap < limit:
            touched.append(i)
    return Scene(planes, obj, mesh, sorted(touched))


def plane_frame(plane: Plane, mesh: trimesh.Trimesh) -> np.ndarray:
    """T_plane_world: z along the plane's normal, origin on the plane under the object's centre."""
    z = plane.normal / np.linalg.norm(plane.normal)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    c = mesh.centroid - (mesh.centroid @ z - plane.offset_m) * z
    T = np.eye(4)
    T[:3, :3] = np.stack([x, y, z])
    T[:3, 3] = -T[:3, :3] @ c
    return T


def choose_plane(
    scene: Scene, choice: PlaneChoice, score: Callable[[trimesh.Trimesh], float] | None = None
) -> tuple[int, dict[int, float]]:
    """The index of the plane to slide on, and the scores of the candidates (``auto``: the
    object's hull in each touched plane's frame scored by ``score``, e.g. a plan's fitness)."""
    if not scene.touched:
        raise ValueError("the object touches none of the planes found")
    if choice in ("table", "wall"):
        candidates = [i for i in scene.touched if scene.planes[i].kind == choice]
        if not candidates:
            kinds = [scene.planes[i].kind for i in scene.touched]
            raise ValueError(f"the object touches no {choice} (it touches: {', '.join(kinds)})")
        key = (
            (lambda i: scene.planes[i].tilt_rad)
            if choice == "table"
            else (lambda i: -scene.planes[i].tilt_rad)
        )
        return min(candidates, key=key), {}
    if score is None:
        raise ValueError("auto choice needs a score")
    scores = {}
    for i in scene.touched:
        local = scene.object_mesh.copy().apply_transform(plane_frame(scene.planes[i], scene.object_mesh))
        scores[i] = float(score(local))
    return max(scores, key=scores.__getitem__), scores


def complete_on_planes(scene: Scene, wall_near_m: float = 0.02) -> Scene:
    """A camera sees an object from one side; the planes it touches hide the rest. Add the
    object's points projected onto each touched plane and rebuild the hull: the hull then
    reaches the surfaces it rests on. On the table, every point (its footprint: it stands on
    it); on a wall, only the points within ``wall_near_m`` of it (m): a box flush on the wall
    gets its hidden back face, a box or a banana touching it with a corner or an end gets that
    corner, not a wedge of phantom volume from its whole outline to the wall."""
    pts = [scene.object_points]
    for i in scene.touched:
        p = scene.planes[i]
        near = scene.object_points
        if p.kind == "wall":
            near = near[p.distance_m(near) <= wall_near_m]
        pts.append(near - np.outer(p.distance_m(near), p.normal))
    allp = np.vstack(pts)
    return Scene(scene.planes, scene.object_points, trimesh.convex.convex_hull(allp), list(scene.touched))
