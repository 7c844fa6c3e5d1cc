"""Builds one URDF of arm + gripper (Double-Scoop or Soft ScoopGripper) for the physics engine.

The arm's packaged URDF is read, its mesh paths made absolute (so the file can live in a cache
folder), and the gripper's links are attached to the flange with a fixed joint. One multibody
for arm and gripper keeps the gripper rigidly on the flange, with no constraint drift.
"""

from __future__ import annotations

import hashlib
import inspect
import os
import xml.etree.ElementTree as ET
from collections.abc import Callable
from pathlib import Path
from types import ModuleType

from scoopcell.planners.robot_models import ArmModel
from scoopcell.sim_cell.grippers.dsg_model import GripperUrdfParts

FLANGE_JOINT = "flange_to_gripper"


def _absolute_mesh_paths(root: ET.Element, model: ArmModel) -> None:
    for mesh in root.iter("mesh"):
        fn = mesh.get("filename", "")
        if fn.startswith("package://"):
            rel = fn[len("package://") :]
            for d in model.package_dirs:
                if (d / rel).exists():
                    mesh.set("filename", str(d / rel))
                    break
            else:
                raise FileNotFoundError(f"{model.name}: mesh {fn} not found under {model.package_dirs}")
        elif not Path(fn).is_absolute():
            mesh.set("filename", str((model.urdf_path.parent / fn).resolve()))


def _render_with_collision_meshes(root: ET.Element) -> None:
    """Draw each arm link with its collision mesh: the packaged visual meshes (COLLADA, up to
    2 MB a link) made the CPU renderer spend 40 % of a palm-camera frame on the arm."""
    for link in root.iter("link"):
        col = link.find("collision/geometry/mesh")
        vis = link.find("visual/geometry/mesh")
        if col is not None and vis is not None:
            vis.set("filename", col.get("filename", ""))
            vis.attrib.pop("scale", None)
            if col.get("scale"):
                vis.set("scale", col.get("scale", ""))


def _rpy_from_matrix(R) -> tuple[float, float, float]:
    from scipy.spatial.transform import Rotation

    r = Rotation.from_matrix(R).as_euler("xyz")
    return (float(r[0]), float(r[1]), float(r[2]))


def generator_key(module: ModuleType) -> str:
    """A short hash of a gripper model generator's source: part of the cache key, so a changed
    model is written anew instead of served stale from the cache."""
    return hashlib.sha1(inspect.getsource(module).encode()).hexdigest()[:12]


def build_arm_with_gripper_urdf(
    model: ArmModel,
    gripper_name: str,
    gripper_key: str,
    gripper_parts: Callable[[Path], GripperUrdfParts],
    cache_dir: Path,
) -> Path:
    """Write (once per distinct ``gripper_key``, e.g. the gripper spec's JSON) and return the
    combined URDF file's path; ``gripper_parts(mesh_dir)`` writes the gripper's meshes and
    gives its links, rooted at the flange frame."""
    key = hashlib.sha1((model.name + gripper_key + "collision-visuals").encode()).hexdigest()[:12]
    out_dir = cache_dir / f"{model.name}_{gripper_name}_{key}"
    out = out_dir / "robot.urdf"
    if out.is_file():
        return out
    out_dir.mkdir(parents=True, exist_ok=True)
    tree = ET.parse(model.urdf_path)
    root = tree.getroot()
    for tr in list(root.iter("transmission")):
        root.remove(tr)
    _absolute_mesh_paths(root, model)
    _render_with_collision_meshes(root)
    parts = gripper_parts(out_dir)
    T = model.T_link_flange
    x, y, z = (float(v) for v in T[:3, 3])
    r, p, yw = _rpy_from_matrix(T[:3, :3])
    joint = (
        f'<joint name="{FLANGE_JOINT}" type="fixed"><parent link="{model.flange_parent_link}"/>'
        f'<child link="{parts.root_link}"/><origin xyz="{x:.6f} {y:.6f} {z:.6f}" rpy="{r:.6f} {p:.6f} {yw:.6f}"/></joint>'
    )
    extra = ET.fromstring(f"<extra>{joint}{parts.xml}</extra>")
    for el in extra:
        root.append(el)
    tmp = out.with_suffix(f".{os.getpid()}.tmp")
    tree.write(tmp, encoding="unicode")
    tmp.replace(out)
    return out
