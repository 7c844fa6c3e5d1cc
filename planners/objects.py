"""Objects as data: an objects file (``config/objects/*.yaml``) lists grasp objects, each a
primitive with its sizes or a triangle mesh (OBJ/STL, a path relative to the file), with its
mass, optional friction, rolling lever, colour and resting pose. ``build_object`` turns an entry
into a ``GraspObject`` (``app.config.loading.load_object_set`` reads a file): a trimesh mesh in the object frame (resting on z = 0, centred on the z
axis, metres), which planners read as its convex hull and the simulation as a convex
decomposition (``sim_cell.object_bodies``).

Primitive frames before the resting pose: sphere, ellipsoid (semi-axes along x, y, z), box
(sizes along x, y, z); cylinder, capsule and frustum are built along z (``axis: x`` lays a
cylinder or capsule along x); the frustum's ``bottom_radius_m`` is at z = 0; a ``cup`` is a
hollow frustum open at the top (with a floor, or none: a ring), an ``open_box`` a hollow box.
``shape_class`` (optional) is what a person would call the shape: sphere, cylinder, hollow,
cuboid (the labels of thesis ch. 4's shape model). ``rest_rpy_deg``
turns the shape (extrinsic x-y-z, degrees) before it is set on its lowest point.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Literal

import numpy as np
import trimesh
from pydantic import Discriminator, Field, Tag, model_validator
from scipy.spatial.transform import Rotation

from scoopcell.planners.specs import NonNegFloat, PositiveFloat, StrictModel

Rgba = tuple[float, float, float, float]


@dataclass(frozen=True)
class GraspObject:
    """One object: its mesh in the object frame (resting on z = 0, centred on the z axis, m;
    convex or not), mass (kg), the sizes an objects table lists (mm), the lever of its rolling
    resistance (m, PyBullet's rolling friction: primitives roll far more freely than real
    things), its friction coefficient with the table and hand when the file gives one, its
    colour, and the shape class a person would give it (sphere, cylinder, hollow, cuboid; None
    when the file does not say)."""

    name: str
    mass_kg: float
    size_mm: tuple[float, ...]
    mesh: trimesh.Trimesh
    rolling_friction_m: float = 0.005
    friction: float | None = None
    rgba: Rgba = (0.8, 0.2, 0.2, 1.0)
    shape_class: str | None = None
    keep_upright: bool = False  # set down only as it rests (a container: its opening up)

    @property
    def com_m(self) -> np.ndarray:
        """The centre of mass in the object frame (m): the mesh's for a closed mesh, else its
        hull's centroid (uniform density)."""
        if self.mesh.is_watertight and self.mesh.volume > 1e-9:
            return np.asarray(self.mesh.center_mass, dtype=float)
        return np.asarray(self.mesh.convex_hull.centroid, dtype=float)

    @property
    def is_convex(self) -> bool:
        """Whether the mesh is closed and fills its convex hull to 5 % of the volume (a box, a
        lumpy closed scan; not a cup, a bent banana, a bracket, nor any open surface, whose
        inside is unknown): then it collides as one piece, its hull."""
        m = self.mesh
        if not m.is_watertight:
            return False
        hull_m3 = float(m.convex_hull.volume)
        return hull_m3 > 0.0 and float(m.volume) >= 0.95 * hull_m3


class _ObjectBase(StrictModel):
    name: Annotated[str, Field(pattern=r"^[a-z0-9_]+$")]
    mass_kg: PositiveFloat
    friction: Annotated[float, Field(gt=0.0, le=3.0)] | None = None
    rolling_friction_m: Annotated[float, Field(ge=0.0, le=0.05)] = 0.005
    rgba: Rgba = (0.8, 0.2, 0.2, 1.0)
    rest_rpy_deg: tuple[float, float, float] = (0.0, 0.0, 0.0)
    # set down only in that resting pose, never on another face (a mug or bowl: opening up)
    keep_upright: bool = False
    size_mm: tuple[PositiveFloat, ...] | None = None  # as a table lists it; default: the extents
    # what a person would call its shape (thesis ch. 4's shape model learns from it); optional
    shape_class: Literal["sphere", "cylinder", "hollow", "cuboid"] | None = None


class SphereObject(_ObjectBase):
    """A sphere of ``radius_m``."""

    shape: Literal["sphere"]
    radius_m: PositiveFloat


class EllipsoidObject(_ObjectBase):
    """An ellipsoid with semi-axes ``radii_m`` along x, y, z; ``seat_m`` (optional) cuts its
    bottom flat that high (m): a soft thing, a stuffed toy, settles on a seat of its own
    weight where a rigid ellipsoid would balance on one point."""

    shape: Literal["ellipsoid"]
    radii_m: tuple[PositiveFloat, PositiveFloat, PositiveFloat]
    seat_m: NonNegFloat = 0.0

    @model_validator(mode="after")
    def _seat_below_the_middle(self) -> EllipsoidObject:
        if self.seat_m >= self.radii_m[2]:
            raise ValueError("an ellipsoid's seat_m must lie below its middle (less than radii_m[2])")
        return self


class BoxObject(_ObjectBase):
    """A box of sizes ``size_m`` along x, y, z."""

    shape: Literal["box"]
    size_m: tuple[PositiveFloat, PositiveFloat, PositiveFloat]


class CylinderObject(_ObjectBase):
    """A cylinder of ``radius_m`` and ``length_m``, its axis along ``axis``."""

    shape: Literal["cylinder"]
    radius_m: PositiveFloat
    length_m: PositiveFloat
    axis: Literal["x", "z"] = "z"
    sections: Annotated[int, Field(ge=6, le=128)] = 20  # facets round the axis


class CapsuleObject(_ObjectBase):
    """A capsule of ``radius_m`` and overall ``length_m`` (caps included), along ``axis``."""

    shape: Literal["capsule"]
    radius_m: PositiveFloat
    length_m: PositiveFloat
    axis: Literal["x", "z"] = "z"

    @model_validator(mode="after")
    def _longer_than_wide(self) -> CapsuleObject:
        if self.length_m < 2 * self.radius_m:
            raise ValueError("a capsule's length_m (caps included) is at least its diameter")
        return self


class FrustumObject(_ObjectBase):
    """A truncated cone: ``bottom_radius_m`` at z = 0, ``top_radius_m`` at ``height_m``."""

    shape: Literal["frustum"]
    bottom_radius_m: NonNegFloat
    top_radius_m: NonNegFloat
    height_m: PositiveFloat

    @model_validator(mode="after")
    def _has_a_face(self) -> FrustumObject:
        if max(self.bottom_radius_m, self.top_radius_m) <= 0.0:
            raise ValueError("a frustum needs one radius above zero")
        return self


class CupObject(_ObjectBase):
    """A round hollow: a frustum (``bottom_radius_m`` at z = 0, ``top_radius_m`` at
    ``height_m``) with walls ``wall_m`` thick, open at the top, with a floor as thick unless
    ``floor`` is false (a ring: a roll of tape)."""

    shape: Literal["cup"]
    bottom_radius_m: PositiveFloat
    top_radius_m: PositiveFloat
    height_m: PositiveFloat
    wall_m: PositiveFloat = 0.003
    floor: bool = True
    sections: Annotated[int, Field(ge=8, le=128)] = 32

    @model_validator(mode="after")
    def _walls_fit(self) -> CupObject:
        if self.wall_m >= min(self.bottom_radius_m, self.top_radius_m) or (
            self.floor and self.wall_m >= self.height_m
        ):
            raise ValueError("wall_m must be less than both radii and the height")
        return self


class OpenBoxObject(_ObjectBase):
    """A box of outer sizes ``size_m`` open at the top, its walls and floor ``wall_m`` thick."""

    shape: Literal["open_box"]
    size_m: tuple[PositiveFloat, PositiveFloat, PositiveFloat]
    wall_m: PositiveFloat = 0.003

    @model_validator(mode="after")
    def _walls_fit(self) -> OpenBoxObject:
        if 2 * self.wall_m >= min(self.size_m[:2]) or self.wall_m >= self.size_m[2]:
            raise ValueError("wall_m must be less than half the box's width and its height")
        return self


class MeshObject(_ObjectBase):
    """A triangle mesh file (OBJ, STL, PLY), ``mesh`` relative to the objects file, in the
    file's units times ``scale`` (a mesh in mm: ``scale: 0.001``)."""

    shape: Literal["mesh"] = "mesh"
    mesh: str
    scale: PositiveFloat = 1.0


def _shape_of(entry: object) -> str | None:
    """An entry's ``shape``; an entry with a ``mesh:`` and no shape is a mesh."""
    if isinstance(entry, dict):
        shape = entry.get("shape", "mesh" if "mesh" in entry else None)
        return shape if isinstance(shape, str) else None
    return getattr(entry, "shape", None)


ObjectEntry = Annotated[
    Annotated[SphereObject, Tag("sphere")]
    | Annotated[EllipsoidObject, Tag("ellipsoid")]
    | Annotated[BoxObject, Tag("box")]
    | Annotated[CylinderObject, Tag("cylinder")]
    | Annotated[CapsuleObject, Tag("capsule")]
    | Annotated[FrustumObject, Tag("frustum")]
    | Annotated[CupObject, Tag("cup")]
    | Annotated[OpenBoxObject, Tag("open_box")]
    | Annotated[MeshObject, Tag("mesh")],
    Discriminator(
        _shape_of,
        custom_error_type="shape",
        custom_error_message=(
            "shape: one of sphere, ellipsoid, box, cylinder, capsule, frustum, cup, open_box, or a mesh: path"
        ),
    ),
]


class ObjectsFile(StrictModel):
    """An objects file: a list of objects with distinct names."""

    objects: Annotated[list[ObjectEntry], Field(min_length=1)]

    @model_validator(mode="after")
    def _names_unique(self) -> ObjectsFile:
        names = [o.name for o in self.objects]
        dup = sorted({n for n in names if names.count(n) > 1})
        if dup:
            raise ValueError(f"object names repeat: {dup}")
        return self


class ObjectsFileError(ValueError):
    """An objects file that cannot be read: the message names the file and the field."""


def _ellipsoid(radii_m: tuple[float, float, float], seat_m: float) -> trimesh.Trimesh:
    """An ellipsoid centred on the origin, its bottom cut flat ``seat_m`` high (the hull of
    its surface points above the cut and the ellipse of the cut)."""
    mesh: trimesh.Trimesh = trimesh.creation.icosphere(subdivisions=2, radius=1.0)
    mesh.apply_scale(radii_m)
    if seat_m <= 0.0:
        return mesh
    a, b, c = radii_m
    z_cut = seat_m - c
    s = float(np.sqrt(1.0 - (z_cut / c) ** 2))
    t = np.linspace(0.0, 2 * np.pi, 48, endpoint=False)
    ring = np.c_[a * s * np.cos(t), b * s * np.sin(t), np.full(len(t), z_cut)]
    above = mesh.vertices[mesh.vertices[:, 2] > z_cut]
    hull: trimesh.Trimesh = trimesh.convex.convex_hull(np.vstack([above, ring]))
    return hull


def _frustum(r_bottom_m: float, r_top_m: float, h_m: float, sections: int = 20) -> trimesh.Trimesh:
    a = np.linspace(0.0, 2 * np.pi, sections, endpoint=False)
    ring = np.stack([np.cos(a), np.sin(a)], 1)
    pts = np.vstack(
        [np.c_[ring * r_bottom_m, np.zeros(sections)], np.c_[ring * r_top_m, np.full(sections, h_m)]]
    )
    hull: trimesh.Trimesh = trimesh.convex.convex_hull(pts)
    return hull


def _hollow(outer: trimesh.Trimesh, inner: trimesh.Trimesh) -> trimesh.Trimesh:
    """``outer`` less ``inner`` (manifold3d's boolean: a closed, watertight shell)."""
    import manifold3d

    def solid(m: trimesh.Trimesh) -> manifold3d.Manifold:
        return manifold3d.Manifold(
            manifold3d.Mesh(
                vert_properties=np.asarray(m.vertices, dtype=np.float32),
                tri_verts=np.asarray(m.faces, dtype=np.uint32),
            )
        )

    out = (solid(outer) - solid(inner)).to_mesh()
    return trimesh.Trimesh(np.asarray(out.vert_properties)[:, :3], np.asarray(out.tri_verts), process=True)


def _cup(e: CupObject) -> trimesh.Trimesh:
    outer = _frustum(e.bottom_radius_m, e.top_radius_m, e.height_m, e.sections)
    z0 = e.wall_m if e.floor else -0.01
    slope = (e.top_radius_m - e.bottom_radius_m) / e.height_m
    r0 = e.bottom_radius_m + slope * z0 - e.wall_m
    r1 = e.top_radius_m + slope * 0.01 - e.wall_m
    inner = _frustum(r0, r1, e.height_m + 0.01 - z0, e.sections)
    inner.apply_translation([0.0, 0.0, z0])
    return _hollow(outer, inner)


def _open_box(e: OpenBoxObject) -> trimesh.Trimesh:
    outer = trimesh.creation.box(e.size_m)
    sx, sy, sz = e.size_m
    inner = trimesh.creation.box((sx - 2 * e.wall_m, sy - 2 * e.wall_m, sz))
    inner.apply_translation([0.0, 0.0, e.wall_m])
    return _hollow(outer, inner)


def _along(mesh: trimesh.Trimesh, axis: str) -> trimesh.Trimesh:
    if axis == "x":
        mesh.apply_transform(trimesh.transformations.rotation_matrix(np.pi / 2, [0, 1, 0]))
    return mesh


def _primitive_mesh(e: ObjectEntry) -> trimesh.Trimesh:
    mesh: trimesh.Trimesh
    if isinstance(e, SphereObject):
        mesh = trimesh.creation.icosphere(subdivisions=2, radius=e.radius_m)
    elif isinstance(e, EllipsoidObject):
        mesh = _ellipsoid(e.radii_m, e.seat_m)
    elif isinstance(e, BoxObject):
        mesh = trimesh.creation.box(e.size_m)
    elif isinstance(e, CylinderObject):
        mesh = _along(
            trimesh.creation.cylinder(radius=e.radius_m, height=e.length_m, sections=e.sections), e.axis
        )
    elif isinstance(e, CapsuleObject):
        body = e.length_m - 2 * e.radius_m
        mesh = _along(trimesh.creation.capsule(height=body, radius=e.radius_m, count=[10, 10]), e.axis)
    elif isinstance(e, FrustumObject):
        mesh = _frustum(e.bottom_radius_m, e.top_radius_m, e.height_m)
    elif isinstance(e, CupObject):
        mesh = _cup(e)
    elif isinstance(e, OpenBoxObject):
        mesh = _open_box(e)
    else:
        raise TypeError(f"not a primitive: {type(e).__name__}")
    return mesh


def _mesh_from_file(e: MeshObject, base_dir: Path, where: str) -> trimesh.Trimesh:
    path = (base_dir / e.mesh).resolve()
    if not path.is_file():
        raise ObjectsFileError(f"{where}: field mesh: no file {path}")
    try:
        loaded = trimesh.load(path, force="mesh", process=True)
    except Exception as err:  # trimesh raises many types for a bad file
        raise ObjectsFileError(f"{where}: field mesh: {path} is not a readable mesh ({err})") from err
    if not isinstance(loaded, trimesh.Trimesh) or len(loaded.faces) < 4:
        raise ObjectsFileError(f"{where}: field mesh: {path} has no triangles")
    mesh = loaded.copy()
    mesh.apply_scale(e.scale)
    ext = mesh.extents
    if ext.max() > 1.0 or ext.min() < 1e-3:
        raise ObjectsFileError(
            f"{where}: field scale: the mesh is {np.round(ext * 1e3, 1).tolist()} mm across"
            " (expected 1 mm to 1 m: is the mesh in mm? then scale: 0.001)"
        )
    return mesh


def floor_offset_m(mesh: trimesh.Trimesh) -> np.ndarray:
    """The translation (m) that centres ``mesh`` on the z axis (bounding box) with its lowest
    point on z = 0."""
    lo, hi = mesh.bounds
    return np.array([-(lo[0] + hi[0]) / 2, -(lo[1] + hi[1]) / 2, -lo[2]])


def rest_on_floor(mesh: trimesh.Trimesh) -> trimesh.Trimesh:
    """A copy centred on the z axis (bounding box) with its lowest point on z = 0."""
    offset = floor_offset_m(mesh)
    mesh = mesh.copy()
    mesh.apply_translation(offset)
    return mesh


def build_object(e: ObjectEntry, base_dir: Path, where: str = "objects file") -> GraspObject:
    """The ``GraspObject`` of one entry (mesh paths relative to ``base_dir``)."""
    mesh = _mesh_from_file(e, base_dir, where) if isinstance(e, MeshObject) else _primitive_mesh(e)
    if any(e.rest_rpy_deg):
        R = np.eye(4)
        R[:3, :3] = Rotation.from_euler("xyz", e.rest_rpy_deg, degrees=True).as_matrix()
        mesh.apply_transform(R)
    mesh = rest_on_floor(mesh)
    size = tuple(e.size_mm) if e.size_mm else tuple(round(float(v) * 1e3, 1) for v in mesh.extents)
    return GraspObject(
        name=e.name,
        mass_kg=e.mass_kg,
        size_mm=size,
        mesh=mesh,
        rolling_friction_m=e.rolling_friction_m,
        friction=e.friction,
        rgba=e.rgba,
        shape_class=e.shape_class,
        keep_upright=e.keep_upright,
    )
