"""Objects as data (``config/objects/*.yaml``): primitives and meshes read from a file, bad
files refused with the file and the field named, non-convex meshes colliding as their CoACD
pieces (a ball dropped in the cup stays in it), the pieces cached by content."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pybullet
import pytest
from pybullet_utils.bullet_client import BulletClient

from scoopcell.app.config.loading import ConfigError
from scoopcell.app.config.objects import load_object_set, pick_objects
from scoopcell.sim_cell.object_bodies import collision_files, create_object_body

ROOT = Path(__file__).resolve().parents[1]
OBJECTS = ROOT / "config" / "objects"


def test_table_3_3_objects_rest_on_the_floor_with_their_listed_sizes() -> None:
    objects = load_object_set()  # the default file: thesis Table 3.3
    assert len(objects) == 11
    assert objects["pasta_pack"].size_mm == (65, 114, 182)
    assert objects["pasta_pack"].mesh.extents == pytest.approx([0.065, 0.114, 0.182])
    assert objects["banana"].mesh.extents == pytest.approx(
        [0.190, 0.036, 0.036], abs=2e-3
    )  # along x (faceted)
    assert objects["chips_can"].mesh.extents[2] == pytest.approx(0.25)  # standing
    for o in objects.values():
        lo, hi = o.mesh.bounds
        assert lo[2] == pytest.approx(0.0, abs=1e-9)
        assert (lo[:2] + hi[:2]) == pytest.approx([0.0, 0.0], abs=1e-9)
        assert o.is_convex == (o.name != "metal_bowl")  # the bowl is a cup: hollow


def _write(tmp_path: Path, text: str) -> Path:
    p = tmp_path / "objects.yaml"
    p.write_text(text)
    return p


@pytest.mark.parametrize(
    ("text", "field"),
    [
        ("objects:\n  - {name: a, shape: sphere, mass_kg: 0.1}\n", "objects[0].sphere.radius_m"),
        ("objects:\n  - {name: a, shape: cone, mass_kg: 0.1}\n", "objects[0]"),
        (
            "objects:\n  - {name: a, shape: sphere, radius_m: 0.02, mass_kg: -1}\n",
            "objects[0].sphere.mass_kg",
        ),
        ("objects:\n  - {name: a, shape: sphere, radius_m: 0.02, mass_kg: 0.1, colour: red}\n", "colour"),
        ("objects:\n  - {name: a, mesh: nowhere.obj, mass_kg: 0.1}\n", "field mesh: no file"),
        (
            "objects:\n  - {name: a, shape: sphere, radius_m: 0.02, mass_kg: 0.1}\n"
            "  - {name: a, shape: box, size_m: [0.02, 0.02, 0.02], mass_kg: 0.1}\n",
            "names repeat",
        ),
        ("objects: []\n", "objects"),
    ],
)
def test_a_bad_objects_file_names_the_file_and_the_field(tmp_path: Path, text: str, field: str) -> None:
    path = _write(tmp_path, text)
    with pytest.raises(ConfigError) as err:
        load_object_set(path)
    assert str(path) in str(err.value) and field in str(err.value)


def test_a_mesh_in_millimetres_without_its_scale_is_refused(tmp_path: Path) -> None:
    path = _write(
        tmp_path,
        f"objects:\n  - {{name: p, mesh: {OBJECTS / 'meshes' / 'scanned_potato.stl'}, mass_kg: 0.1}}\n",
    )
    with pytest.raises(ConfigError, match=r"scale: 0\.001"):
        load_object_set(path)
    path.write_text(path.read_text().replace("mass_kg: 0.1", "mass_kg: 0.1, scale: 0.001"))
    potato = load_object_set(path)["p"]
    assert 0.07 < potato.mesh.extents.max() < 0.09  # 78 mm
    assert not potato.mesh.is_watertight and not potato.is_convex  # a scan with holes


def test_unknown_object_names_list_the_known_ones() -> None:
    with pytest.raises(ConfigError, match="known: banana, apple"):
        pick_objects(load_object_set(), ["pear"], "--object")


def test_a_ball_dropped_in_the_cup_stays_inside_it_and_the_pieces_are_cached(tmp_path: Path) -> None:
    """The cup collides as CoACD's pieces, not its hull: a 15 mm ball dropped into it comes to
    rest inside, below the rim (on a hull it would rest on top, 9 cm up)."""
    cup = load_object_set(OBJECTS / "own_meshes.yaml")["cup"]
    assert not cup.is_convex
    visual, pieces = collision_files(cup, tmp_path)
    assert len(pieces) > 3 and visual.is_file()
    stamp = [p.stat().st_mtime_ns for p in pieces]
    assert collision_files(cup, tmp_path)[1] == pieces  # the second call reads the cache
    assert [p.stat().st_mtime_ns for p in pieces] == stamp
    bc = BulletClient(connection_mode=pybullet.DIRECT)
    try:
        bc.setGravity(0, 0, -9.81)
        bc.createMultiBody(0, bc.createCollisionShape(pybullet.GEOM_PLANE))
        body = create_object_body(bc, cup, (0.0, 0.0, float(cup.com_m[2])), (0, 0, 0, 1), tmp_path, 0.6)
        ball = bc.createMultiBody(0.01, bc.createCollisionShape(pybullet.GEOM_SPHERE, radius=0.0075))
        bc.resetBasePositionAndOrientation(ball, [0.0, 0.0, 0.15], [0, 0, 0, 1])
        for _ in range(480):
            bc.stepSimulation()
        p = np.asarray(bc.getBasePositionAndOrientation(ball)[0])
        assert p[2] < 0.05, f"the ball rests at {p} (on the cup's hull, not in it)"
        assert np.linalg.norm(p[:2]) < 0.035
        assert bc.getContactPoints(ball, body)
    finally:
        bc.disconnect()


def test_plan_takes_an_objects_file_and_a_mesh_object() -> None:
    out = subprocess.run(
        [sys.executable, "-m", "scoopcell.app.cli", "plan", "scoop-grasp", "--objects",
         str(OBJECTS / "own_meshes.yaml"), "--object", "l_bracket", "--json"],
        capture_output=True, text=True, timeout=120, check=False,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    plan = json.loads(out.stdout)
    assert plan["object"] == "l_bracket" and plan["fitness"] > 0.0
    bad = subprocess.run(
        [sys.executable, "-m", "scoopcell.app.cli", "plan", "scoop-grasp", "--objects",
         str(OBJECTS / "own_meshes.yaml"), "--object", "apple"],
        capture_output=True, text=True, timeout=120, check=False,
    )  # fmt: skip
    assert bad.returncode == 2 and "unknown object 'apple'" in bad.stderr and "cup" in bad.stderr


def _tipped_and_let_go(tmp_path: Path, text: str) -> float:
    """The object of a one-entry file set down tipped 12° about x and let go for 2 s: how far
    its z axis leans at the end (rad)."""
    obj = next(iter(load_object_set(_write(tmp_path, text)).values()))
    bc = BulletClient(connection_mode=pybullet.DIRECT)
    try:
        bc.setGravity(0, 0, -9.81)
        bc.createMultiBody(0, bc.createCollisionShape(pybullet.GEOM_PLANE))
        q = pybullet.getQuaternionFromEuler((np.radians(12.0), 0.0, 0.0))
        body = create_object_body(bc, obj, (0.0, 0.0, float(obj.com_m[2]) + 0.01), q, tmp_path, 0.6)
        for _ in range(480):
            bc.stepSimulation()
        R = np.asarray(pybullet.getMatrixFromQuaternion(bc.getBasePositionAndOrientation(body)[1])).reshape(
            3, 3
        )
        return float(np.arccos(np.clip(R[2, 2], -1.0, 1.0)))
    finally:
        bc.disconnect()


def test_a_seated_ellipsoid_keeps_its_sizes_and_rights_itself_where_a_rigid_one_falls(tmp_path: Path) -> None:
    """A stuffed toy of Table 4.3's 140 × 70 × 140 mm, as an ellipsoid with a 15 mm seat: its
    sizes are kept, its bottom is flat, and tipped 12° onto its narrow side it rocks back; the
    same ellipsoid without a seat, balanced on its end, falls over."""
    seated = "objects:\n  - {name: toy, shape: ellipsoid, radii_m: [0.070, 0.035, 0.0775], seat_m: 0.015, mass_kg: 0.102}\n"
    obj = next(iter(load_object_set(_write(tmp_path, seated)).values()))
    assert obj.mesh.extents == pytest.approx([0.14, 0.07, 0.14], abs=1e-3)
    bottom = obj.mesh.vertices[obj.mesh.vertices[:, 2] < 1e-6]
    assert np.ptp(bottom[:, 0]) > 0.07 and np.ptp(bottom[:, 1]) > 0.035  # a 82 × 41 mm seat
    assert _tipped_and_let_go(tmp_path, seated) < np.radians(2.0)
    rigid = "objects:\n  - {name: toy, shape: ellipsoid, radii_m: [0.070, 0.035, 0.070], mass_kg: 0.102}\n"
    assert _tipped_and_let_go(tmp_path, rigid) > np.radians(45.0)
    with pytest.raises(ConfigError, match="seat_m"):
        load_object_set(_write(tmp_path, seated.replace("seat_m: 0.015", "seat_m: 0.08")))
