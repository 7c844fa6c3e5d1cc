"""The simulated tray cell: one PyBullet world with the arm, the Double-Scoop Gripper,
furniture, containers and food (clock and stepping: ``sim_cell.physics_world``)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pybullet

from scoopcell.planners.robot_models import load_arm_model
from scoopcell.planners.tray.cell_spec import CellSpec, ItemCatalogue
from scoopcell.sim_cell.furniture import add_box_obstacle, add_container, add_table
from scoopcell.sim_cell.grippers import dsg_model
from scoopcell.sim_cell.physics_world import PhysicsWorld, body_names, load_fixed_robot
from scoopcell.sim_cell.robot_assembly import FLANGE_JOINT, build_arm_with_gripper_urdf, generator_key
from scoopcell.sim_cell.tray.food import spawn_item


@dataclass(frozen=True)
class RobotIndices:
    """PyBullet joint and link indices of the arm-with-gripper body."""

    arm_joints: tuple[int, ...]
    arm_max_force_nm: tuple[float, ...]
    finger_joints: tuple[int, ...]
    hinge_joints: tuple[int, ...]
    scoop_links: tuple[int, ...]
    finger_links: tuple[int, ...]
    flange_joint: int
    tcp_link: int
    camera_link: int


@dataclass
class SpawnedItem:
    """A food item in the world: its body id, item name and kind."""

    body: int
    name: str
    kind: str


def default_cache_dir() -> Path:
    """Where generated URDFs and meshes are written (inside the project, ignored by git)."""
    return Path.cwd() / ".cache" / "models"


class SimWorld(PhysicsWorld):
    """A seeded PyBullet cell built from a cell spec and an item catalogue."""

    def __init__(
        self,
        cell: CellSpec,
        items: ItemCatalogue,
        seed: int = 0,
        gui: bool = False,
        cache_dir: Path | None = None,
    ) -> None:
        super().__init__(cell.sim, seed=seed, gui=gui)
        self.cell = cell
        self.items = items
        bc = self.bc
        self.table = add_table(bc)
        self.furniture = {f.name: add_box_obstacle(bc, f) for f in cell.furniture}
        self.containers = {c.name: add_container(bc, c) for c in cell.containers}
        self.arm_model = load_arm_model(cell.arm.model)
        urdf = build_arm_with_gripper_urdf(
            self.arm_model,
            "dsg",
            cell.gripper.model_dump_json() + generator_key(dsg_model),
            lambda mesh_dir: dsg_model.gripper_urdf_parts(cell.gripper, mesh_dir),
            cache_dir or default_cache_dir(),
        )
        self.robot = load_fixed_robot(bc, urdf, cell.arm.base_pose)
        self.idx: RobotIndices = self._index_robot()
        for link in (-1, *self.idx.arm_joints):  # the arm's links are drawn with collision meshes
            bc.changeVisualShape(self.robot, link, rgbaColor=[0.62, 0.66, 0.72, 1.0])
        self.items_in_world: list[SpawnedItem] = []
        self._items_spawned = 0
        self._reset_arm(np.asarray(cell.arm.home_q_rad))

    # -- construction -------------------------------------------------------------------
    def _index_robot(self) -> RobotIndices:
        names = body_names(self.bc, self.robot)
        by_joint, by_link, limits = names.joints, names.links, names.max_force_nm
        arm = tuple(by_joint[n] for n in self.arm_model.joint_names)
        return RobotIndices(
            arm_joints=arm,
            arm_max_force_nm=tuple(limits[n] for n in self.arm_model.joint_names),
            finger_joints=tuple(by_joint[n] for n in dsg_model.FINGER_JOINTS),
            hinge_joints=tuple(by_joint[n] for n in dsg_model.HINGE_JOINTS),
            scoop_links=tuple(by_link[n] for n in dsg_model.SCOOP_LINKS),
            finger_links=tuple(by_link[n] for n in ("dsg_finger_r", "dsg_finger_l")),
            flange_joint=by_joint[FLANGE_JOINT],
            tcp_link=by_link[dsg_model.TCP_LINK],
            camera_link=by_link[dsg_model.CAMERA_LINK],
        )

    def _reset_arm(self, q: np.ndarray) -> None:
        self.set_arm_joints(q)
        # Hinges are passive springs: switch off their default velocity motors.
        for j in self.idx.hinge_joints:
            self.bc.setJointMotorControl2(self.robot, j, pybullet.VELOCITY_CONTROL, force=0.0)
        for link in (*self.idx.scoop_links, *self.idx.finger_links):
            self.bc.changeDynamics(self.robot, link, lateralFriction=0.35)

    # -- food ---------------------------------------------------------------------------
    def spawn(
        self, item_name: str, xy_m: tuple[float, float], floor_z_m: float, yaw_rad: float
    ) -> SpawnedItem:
        """Spawn item ``item_name`` of the catalogue resting on a floor at ``floor_z_m``."""
        spec = self.items.get(item_name)
        body = spawn_item(self.bc, spec, xy_m, floor_z_m, yaw_rad)
        s = SpawnedItem(body=body, name=f"{item_name}_{self._items_spawned}", kind=item_name)
        self._items_spawned += 1  # names stay unique after a restock
        self.items_in_world.append(s)
        return s

    def remove_items(self) -> None:
        """Take every spawned item out of the world (a kitchen clearing the tray and the pans)."""
        with self.lock:
            for item in self.items_in_world:
                self.bc.removeBody(item.body)
            self.items_in_world.clear()

    def item_position(self, item: SpawnedItem) -> np.ndarray:
        """Centre of an item's body in the world, metres."""
        return np.asarray(self.bc.getBasePositionAndOrientation(item.body)[0])
