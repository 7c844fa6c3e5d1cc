"""The declutter system's cell service (``scoopcell serve`` of a ``kind: declutter`` task
file): an order on ``start`` (``{"order": {"max_actions"?, "max_failures_in_row"?}}``), the
learned policy's actions with the Soft ScoopGripper run by ``DeclutterOrder`` on the shared
state runner, over the four device clients the SSG's services share."""

from __future__ import annotations

import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import zenoh

from scoopcell.app.config.kinds import find_config
from scoopcell.app.config.loading import ConfigError, read_yaml, validate
from scoopcell.app.declutter.config import (
    DeclutterCellFile,
    DeclutterOrderConfig,
    DeclutterTask,
    load_cell_file,
)
from scoopcell.app.declutter.policy import QPolicy, load_model
from scoopcell.app.declutter.session import bin_release_pose
from scoopcell.app.services.cell_service import Printer
from scoopcell.app.services.ssg_order_service import SsgOrderService, log_event
from scoopcell.behaviors.declutter.machine import DECLUTTER_ORDER_MACHINE
from scoopcell.behaviors.declutter.order import DeclutterContext, DeclutterOrder
from scoopcell.behaviors.declutter.ssg_primitives import SsgDeclutterSettings, ssg_approach_pose
from scoopcell.behaviors.grasp_order import OrderSettings
from scoopcell.planners.declutter.actions import PixelAction
from scoopcell.planners.declutter.heightmap import Heightmap
from scoopcell.planners.declutter.reach import ReachCheck
from scoopcell.planners.declutter.ssg_rules import SsgGraspRules
from scoopcell.planners.grippers.ssg import SoftScoopGripperSpec
from scoopcell.planners.kinematics import cell_arm_kinematics


@dataclass(frozen=True)
class ResolvedDeclutterTask:
    """A declutter task with its cell file loaded and its policy."""

    path: Path
    task: DeclutterTask
    cell: DeclutterCellFile
    cell_path: Path
    policy: QPolicy
    policy_path: Path


def ssg_declutter_settings(cell: DeclutterCellFile) -> SsgDeclutterSettings:
    """The SSG primitives' settings in ``cell``: its home, the bin's release pose, the defaults."""
    return SsgDeclutterSettings(tuple(cell.arm.home_q_rad), np.asarray(bin_release_pose(cell)))


def reach_check(cell: DeclutterCellFile) -> ReachCheck:
    """Whether the cell's arm would start an action (the served policy's ``feasible``)."""
    assert isinstance(cell.gripper, SoftScoopGripperSpec)
    spec, settings, rules = cell.gripper, ssg_declutter_settings(cell), SsgGraspRules()

    def approach(action: PixelAction, hm: Heightmap) -> np.ndarray:
        return ssg_approach_pose(action, hm, spec, settings, rules)

    kin = cell_arm_kinematics(cell.arm, spec.T_flange_tcp(), cell.safety)
    return ReachCheck(
        kin,
        approach,
        np.asarray(cell.arm.home_q_rad),
        cell.safety.workspace_min_m,
        cell.safety.workspace_max_m,
    )


def load_declutter_task(path: Path) -> ResolvedDeclutterTask:
    """Load and check the task, its cell and its policy (ConfigError naming file and field)."""
    task = validate(DeclutterTask, read_yaml(path), path)
    cell_path = (path.parent / task.cell).resolve()
    cell = load_cell_file(cell_path)
    if not isinstance(cell.gripper, SoftScoopGripperSpec):
        raise ConfigError(f"{path}: field cell: a served declutter cell has the SSG (gripper.model: ssg)")
    policy_path = find_config(task.policy)
    try:
        net, _ = load_model(policy_path)
    except (ValueError, FileNotFoundError) as e:
        raise ConfigError(f"{path}: field policy: {e}") from None
    return ResolvedDeclutterTask(path, task, cell, cell_path, QPolicy(net, reach_check(cell)), policy_path)


class DeclutterService(SsgOrderService):
    """The decluttering cell on zenoh (see ``app.services.cell_service``)."""

    def __init__(
        self,
        resolved: ResolvedDeclutterTask,
        session: zenoh.Session,
        runs_dir: Path,
        say: Printer | None = None,
    ) -> None:
        self.resolved = resolved
        z = resolved.cell.zenoh
        super().__init__(
            resolved.cell.cell_id, z.call_timeout_s, session, runs_dir, DECLUTTER_ORDER_MACHINE, say
        )

    def _start_order(self, body: dict[str, Any]) -> dict[str, Any]:
        req = self._order_from(
            DeclutterOrderConfig, body, '{"order": {"max_actions"?, "max_failures_in_row"?}}'
        ).order
        cell, task = self.resolved.cell, self.resolved.task
        assert isinstance(cell.gripper, SoftScoopGripperSpec)
        log = self._open_run(
            self.resolved, "declutter", req.model_dump(), policy=str(self.resolved.policy_path)
        )
        home = tuple(cell.arm.home_q_rad)
        ctx = DeclutterContext(
            camera=self.bench.camera,
            chooser=self.resolved.policy,
            workspace=cell.workspace,
            spec=cell.gripper,
            settings=ssg_declutter_settings(cell),
            max_failures_in_row=req.max_failures_in_row,
        )
        self._begin([])
        executor = DeclutterOrder(
            self.bench.arm,
            self.bench.hand,
            ctx,
            req.max_actions,
            self.controller,
            OrderSettings(home, wait_in_fault=True, time_limit_s=task.time_limit_s),
            on_event=lambda name, data: log_event(log, name, data),
            on_progress=self._progress,
        )
        self._begin([r.line for r in executor.results])
        self._launch(log, time.monotonic, executor.run, lambda results: self._finish(log, results))
        return {"run_id": log.run_id}
