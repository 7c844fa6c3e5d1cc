"""Where the arm models come from and where their flanges are.

Both arms are loaded from packages, never downloaded: the UR5 from ``example-robot-data``
(its meshes resolve under ``<site-packages>/cmeel.prefix/share``) and the KUKA LBR iiwa 7
from ``pybullet_data``. The same URDF feeds pinocchio (kinematics) and pybullet (physics).
"""

from __future__ import annotations

import math
import sysconfig
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation


@dataclass(frozen=True)
class ArmModel:
    """An arm's URDF and the names the rest of scoopcell needs.

    ``T_link_flange`` places the flange frame (z out of the flange) in ``flange_parent_link``.
    """

    name: str
    urdf_path: Path
    package_dirs: tuple[Path, ...]
    joint_names: tuple[str, ...]
    flange_parent_link: str
    T_link_flange: np.ndarray

    @property
    def dof(self) -> int:
        """Number of actuated joints."""
        return len(self.joint_names)


def _transform(xyz: tuple[float, float, float], rpy: tuple[float, float, float]) -> np.ndarray:
    T = np.eye(4)
    T[:3, :3] = Rotation.from_euler("xyz", rpy).as_matrix()
    T[:3, 3] = xyz
    return T


def _site_packages() -> Path:
    return Path(sysconfig.get_paths()["purelib"])


def load_arm_model(name: str) -> ArmModel:
    """The packaged model of arm ``name`` ("ur5" or "iiwa7"); FileNotFoundError if not installed."""
    if name == "ur5":
        share = _site_packages() / "cmeel.prefix" / "share"
        urdf = share / "example-robot-data" / "robots" / "ur_description" / "urdf" / "ur5_robot.urdf"
        model = ArmModel(
            name="ur5",
            urdf_path=urdf,
            package_dirs=(share,),
            joint_names=(
                "shoulder_pan_joint",
                "shoulder_lift_joint",
                "elbow_joint",
                "wrist_1_joint",
                "wrist_2_joint",
                "wrist_3_joint",
            ),
            flange_parent_link="wrist_3_link",
            # UR's tool0: 82.3 mm along wrist_3's y axis, z pointing out of the flange.
            T_link_flange=_transform((0.0, 0.0823, 0.0), (-math.pi / 2, 0.0, 0.0)),
        )
    elif name == "iiwa7":
        import pybullet_data

        urdf = Path(pybullet_data.getDataPath()) / "kuka_iiwa" / "model.urdf"
        model = ArmModel(
            name="iiwa7",
            urdf_path=urdf,
            package_dirs=(urdf.parent,),
            joint_names=tuple(f"lbr_iiwa_joint_{i}" for i in range(1, 8)),
            flange_parent_link="lbr_iiwa_link_7",
            T_link_flange=_transform((0.0, 0.0, 0.045), (0.0, 0.0, 0.0)),
        )
    else:
        raise ValueError(f"unknown arm model {name!r} (known: ur5, iiwa7)")
    if not model.urdf_path.is_file():
        raise FileNotFoundError(f"arm model {name}: {model.urdf_path} is not installed")
    return model
