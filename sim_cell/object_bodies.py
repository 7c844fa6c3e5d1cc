"""Grasp objects (``planners.objects.GraspObject``) as PyBullet bodies: a convex object is one
convex mesh; any other (non-convex, or an open scanned surface) is a compound of the convex
pieces CoACD decomposes it into. The pieces are written once per shape under the cache folder,
named by a digest of the mesh and the decomposition's settings, so a changed mesh is a new
entry, never a stale one, and a campaign's workers share them. The visual shape is the mesh
itself (what the depth camera sees).

Frames: the body's frame is the object frame moved to the object's centre of mass
(``GraspObject.com_m``), axes unchanged.
"""

from __future__ import annotations

import hashlib
import json
import logging
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet
import trimesh
from pybullet_utils.bullet_client import BulletClient

from scoopcell.planners.objects import GraspObject

log = logging.getLogger(__name__)

COLLISION_MARGIN_M = 1e-4  # Bullet's default 4 cm pads (1 mm on meshes) round small shapes off


@dataclass(frozen=True)
class DecompositionSettings:
    """CoACD's settings: ``threshold`` the concavity each piece may keep (smaller: more
    pieces), at most ``max_pieces``, its seed (the pieces are deterministic given all three)."""

    threshold: float = 0.1
    max_pieces: int = 8
    seed: int = 0


def _digest(mesh: trimesh.Trimesh, settings: DecompositionSettings | None) -> str:
    """The shape's key: its triangles and, for a decomposed one, CoACD's settings."""
    h = hashlib.sha1()
    h.update(np.ascontiguousarray(mesh.vertices, dtype=np.float64).tobytes())
    h.update(np.ascontiguousarray(mesh.faces, dtype=np.int64).tobytes())
    h.update(json.dumps(settings.__dict__ if settings else "hull", sort_keys=True).encode())
    return h.hexdigest()[:16]


def convex_pieces(mesh: trimesh.Trimesh, settings: DecompositionSettings) -> list[trimesh.Trimesh]:
    """CoACD's convex decomposition of ``mesh`` (any triangle mesh; open ones are made
    manifold first)."""
    import coacd

    coacd.set_log_level("error")
    parts = coacd.run_coacd(
        coacd.Mesh(np.asarray(mesh.vertices), np.asarray(mesh.faces)),
        threshold=settings.threshold,
        max_convex_hull=settings.max_pieces,
        preprocess_mode="auto",
        preprocess_resolution=20,
        resolution=500,
        mcts_nodes=8,
        mcts_iterations=30,
        mcts_max_depth=2,
        seed=settings.seed,
    )
    return [trimesh.Trimesh(v, f, process=False) for v, f in parts]


def collision_files(
    obj: GraspObject, cache_dir: Path, settings: DecompositionSettings | None = None
) -> tuple[Path, list[Path]]:
    """(the visual mesh file, the convex collision piece files) of ``obj`` in the body frame,
    made on first use under ``cache_dir/objects/<name>-<digest>/``."""
    s = settings or DecompositionSettings()
    key = _digest(obj.mesh, None if obj.is_convex else s)
    folder = cache_dir / "objects" / f"{obj.name}-{key}"
    done = folder / "pieces.json"
    if not done.is_file():
        folder.parent.mkdir(parents=True, exist_ok=True)
        tmp = folder.parent / f".{folder.name}.{os.getpid()}"
        shutil.rmtree(tmp, ignore_errors=True)
        tmp.mkdir()
        centred = obj.mesh.copy()
        centred.apply_translation(-obj.com_m)
        centred.export(tmp / "visual.obj")
        if obj.is_convex:
            pieces = [centred.convex_hull]
        else:
            log.info("decomposing %s into convex pieces (CoACD, once per shape)", obj.name)
            pieces = convex_pieces(centred, s)
        for i, piece in enumerate(pieces):
            piece.export(tmp / f"piece_{i:02d}.obj")
        (tmp / "pieces.json").write_text(json.dumps({"object": obj.name, "pieces": len(pieces)}))
        try:
            tmp.replace(folder)
        except OSError:  # another worker finished first: theirs is the same shape
            shutil.rmtree(tmp, ignore_errors=True)
    n = int(json.loads(done.read_text())["pieces"])
    return folder / "visual.obj", [folder / f"piece_{i:02d}.obj" for i in range(n)]


def create_object_body(
    bc: BulletClient,
    obj: GraspObject,
    position_m: tuple[float, float, float],
    quaternion_xyzw: tuple[float, float, float, float],
    cache_dir: Path,
    lateral_friction: float,
) -> int:
    """A dynamic body for ``obj`` (its mass, its rolling lever, ``lateral_friction`` unless
    the object gives its own) with its centre of mass at ``position_m`` (world); the body id."""
    visual, pieces = collision_files(obj, cache_dir)
    col = bc.createCollisionShapeArray(
        shapeTypes=[pybullet.GEOM_MESH] * len(pieces), fileNames=[str(p) for p in pieces]
    )
    vis = bc.createVisualShape(pybullet.GEOM_MESH, fileName=str(visual), rgbaColor=list(obj.rgba))
    body = int(
        bc.createMultiBody(
            obj.mass_kg, col, vis, basePosition=list(position_m), baseOrientation=list(quaternion_xyzw)
        )
    )
    bc.changeDynamics(
        body,
        -1,
        lateralFriction=obj.friction if obj.friction is not None else lateral_friction,
        rollingFriction=obj.rolling_friction_m,
        spinningFriction=0.001,
        linearDamping=0.04,
        angularDamping=0.04,
        collisionMargin=COLLISION_MARGIN_M,
    )
    return body
