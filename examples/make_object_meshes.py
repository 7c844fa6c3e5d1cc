"""Writes the mesh objects of ``config/objects/own_meshes.yaml`` (our own shapes, none from the
thesis) into ``config/objects/meshes/``: a cup (hollow, open: non-convex), a bent banana (a
tube along an arc: non-convex), an L bracket (non-convex prism) and a scanned-like potato (a
noisy closed blob with holes cut in it, in millimetres, as STL — the way a scan arrives);
and the two wooden toys of thesis Table 7.2 (``config/objects/topology_test.yaml``): a
triangular prism and a bridge (a beam on two legs).
Seeded: rerunning writes the same files.

    .venv/bin/python examples/make_object_meshes.py
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import trimesh

OUT = Path(__file__).resolve().parents[1] / "config" / "objects" / "meshes"


def cup(r_out_m: float = 0.04, h_m: float = 0.09, wall_m: float = 0.005) -> trimesh.Trimesh:
    """A cup revolved from its profile: outer wall, rim, inner wall, inner floor (watertight)."""
    profile = np.array(
        [
            [0.0, 0.0],
            [r_out_m, 0.0],
            [r_out_m, h_m],
            [r_out_m - wall_m, h_m],
            [r_out_m - wall_m, wall_m],
            [0.0, wall_m],
        ]
    )
    return trimesh.creation.revolve(profile, sections=32)


def bent_tube(radius_m: float = 0.018, arc_radius_m: float = 0.16, arc_rad: float = 1.2) -> trimesh.Trimesh:
    """A tube of ``radius_m`` along a circular arc in the x-z plane, closed by flat ends."""
    rings, sides = 24, 16
    a = np.linspace(-arc_rad / 2, arc_rad / 2, rings)
    centre = np.stack([arc_radius_m * np.sin(a), np.zeros(rings), arc_radius_m * (1 - np.cos(a))], 1)
    tangent = np.stack([np.cos(a), np.zeros(rings), np.sin(a)], 1)
    normal = np.cross(tangent, [0.0, 1.0, 0.0])
    taper = 1.0 - 0.5 * np.abs(a / (arc_rad / 2)) ** 3  # thinner toward the ends
    phi = np.linspace(0.0, 2 * np.pi, sides, endpoint=False)
    verts = (
        centre[:, None]
        + (radius_m * taper)[:, None, None]
        * (np.cos(phi)[None, :, None] * normal[:, None] + np.sin(phi)[None, :, None] * np.array([0, 1.0, 0]))
    ).reshape(-1, 3)
    faces = []
    for i in range(rings - 1):
        for j in range(sides):
            p, q = i * sides + j, i * sides + (j + 1) % sides
            faces += [[p, p + sides, q], [q, p + sides, q + sides]]
    ends = len(verts)
    verts = np.vstack([verts, centre[0], centre[-1]])
    for j in range(sides):
        faces.append([ends, j, (j + 1) % sides])
        last = (rings - 1) * sides
        faces.append([ends + 1, last + (j + 1) % sides, last + j])
    mesh = trimesh.Trimesh(verts, np.asarray(faces))
    mesh.fix_normals()
    return mesh


def l_bracket(leg_m: float = 0.08, width_m: float = 0.05, thick_m: float = 0.015) -> trimesh.Trimesh:
    """An L-shaped prism: the L (legs ``leg_m``, ``thick_m`` thick) in x-z, ``width_m`` along y."""
    outline = np.array(
        [[0, 0], [leg_m, 0], [leg_m, thick_m], [thick_m, thick_m], [thick_m, leg_m], [0, leg_m]], dtype=float
    )
    n = len(outline)
    front = np.c_[outline[:, 0], np.full(n, -width_m / 2), outline[:, 1]]
    back = np.c_[outline[:, 0], np.full(n, width_m / 2), outline[:, 1]]
    verts = np.vstack([front, back])
    cap = [[0, 1, 2], [0, 2, 3], [0, 3, 4], [0, 4, 5]]  # the L's fan from its corner
    faces = [f[::-1] for f in cap] + [[a + n, b + n, c + n] for a, b, c in cap]
    for i in range(n):
        j = (i + 1) % n
        faces += [[i, j, j + n], [i, j + n, i + n]]
    mesh = trimesh.Trimesh(verts, np.asarray(faces))
    mesh.fix_normals()
    return mesh


def scanned_potato(seed: int = 7) -> trimesh.Trimesh:
    """A 75 × 55 × 45 mm lumpy blob in millimetres with two small holes, as a scan gives it."""
    rng = np.random.default_rng(seed)
    blob = trimesh.creation.icosphere(subdivisions=3, radius=1.0)
    v = blob.vertices
    bumps = sum(
        rng.uniform(0.03, 0.08) * np.sin(v @ rng.normal(size=3) * rng.uniform(1.5, 3.0) + rng.uniform(0, 6))
        for _ in range(6)
    )
    v = v * (1.0 + bumps)[:, None] * np.array([37.5, 27.5, 22.5])
    v += rng.normal(scale=0.3, size=v.shape)  # sensor noise, in mm
    keep = np.ones(len(blob.faces), bool)
    for centre in rng.normal(size=(2, 3)):
        c = centre / np.linalg.norm(centre)
        keep &= blob.vertices[blob.faces].mean(1) @ c < 0.97  # a small cap missing: a hole
    return trimesh.Trimesh(v, blob.faces[keep], process=False)


def triangular_toy(side_m: float = 0.06, depth_m: float = 0.03) -> trimesh.Trimesh:
    """A wooden toy block: an equilateral triangular prism lying on one of its faces (convex)."""
    h = side_m * np.sqrt(3) / 2
    tri = [(-side_m / 2, 0.0), (side_m / 2, 0.0), (0.0, h)]
    pts = [(x, y, z) for x, z in tri for y in (-depth_m / 2, depth_m / 2)]
    hull: trimesh.Trimesh = trimesh.convex.convex_hull(np.array(pts))
    return hull


def bridge_toy(length_m: float = 0.09, depth_m: float = 0.03, height_m: float = 0.045) -> trimesh.Trimesh:
    """A wooden bridge block: a beam on two legs with an arch-like gap under it (non-convex)."""
    leg = length_m * 0.25
    beam_h = height_m * 0.4
    parts = [
        trimesh.creation.box(
            (leg, depth_m, height_m), trimesh.transformations.translation_matrix((x, 0, height_m / 2))
        )
        for x in (-(length_m - leg) / 2, (length_m - leg) / 2)
    ]
    parts.append(
        trimesh.creation.box(
            (length_m, depth_m, beam_h),
            trimesh.transformations.translation_matrix((0, 0, height_m - beam_h / 2)),
        )
    )
    union: trimesh.Trimesh = trimesh.boolean.union(parts, engine="manifold")
    return union


def main() -> None:
    OUT.mkdir(parents=True, exist_ok=True)
    cup().export(OUT / "cup.obj")
    bent_tube().export(OUT / "bent_banana.obj")
    l_bracket().export(OUT / "l_bracket.obj")
    scanned_potato().export(OUT / "scanned_potato.stl")
    triangular_toy().export(OUT / "triangular_toy.obj")
    bridge_toy().export(OUT / "bridge_toy.obj")
    for p in sorted(OUT.iterdir()):
        print(p.relative_to(OUT.parents[2]), p.stat().st_size, "bytes")


if __name__ == "__main__":
    main()
