"""The decluttering system's config files: a training file (which cell, objects, primitives,
how many transitions, the learner's constants) and an evaluation file (the test cases, runs
per scene, when a run ends). Paths are relative to the file, or name a packaged config."""

from __future__ import annotations

from pathlib import Path
from typing import Annotated, Literal

import yaml
from pydantic import Field, model_validator

from scoopcell.app.config.kinds import find_config
from scoopcell.app.config.loading import read_yaml, validate
from scoopcell.devices.zenoh_config import ZenohSettings
from scoopcell.planners.declutter.cell_spec import DeclutterCellSpec
from scoopcell.planners.declutter.q_learning import LearningSettings, OptimizerKind
from scoopcell.planners.declutter.q_network import TrunkKind
from scoopcell.planners.specs import StrictModel

Positive = Annotated[int, Field(ge=1)]


class LearningConfig(StrictModel):
    """``LearningSettings`` as config (thesis ch. 5.2.3's values by default)."""

    gamma: Annotated[float, Field(ge=0.0, lt=1.0)] = 0.5
    optimizer: OptimizerKind = "sgd"
    lr: Annotated[float, Field(gt=0.0)] = 1e-4
    momentum: Annotated[float, Field(ge=0.0, lt=1.0)] = 0.9
    weight_decay: Annotated[float, Field(ge=0.0)] = 2.0**-5
    epsilon_start: Annotated[float, Field(ge=0.0, le=1.0)] = 0.5
    epsilon_end: Annotated[float, Field(ge=0.0, le=1.0)] = 0.1
    epsilon_decay_steps: Positive = 1000
    target_update_steps: Positive = 50

    def settings(self) -> LearningSettings:
        """The learner's settings."""
        return LearningSettings(**self.model_dump())


class TrainConfig(StrictModel):
    """A training run: ``transitions`` actions in simulation, scenes of ``objects_per_scene``
    of ``training_objects`` (a new scene when cleared or after ``max_failures_in_row``
    failures), ``workers`` rollout processes, ``replay_per_step`` prioritised replays learned
    after each new transition, a checkpoint every ``checkpoint_every`` transitions."""

    kind: Literal["declutter"] = "declutter"
    cell: Path
    objects: Path
    training_objects: list[str] = Field(min_length=1)
    primitives: list[Literal["grasp", "push"]] = Field(min_length=1)
    objects_per_scene: Positive = 12
    max_failures_in_row: Positive = 10
    transitions: Positive = 2000
    workers: Positive = 2
    seed: int = 0
    width: Positive = 32
    trunk: TrunkKind = "compact"  # the Q-network's trunk (``q_network``)
    replay_per_step: Annotated[int, Field(ge=0)] = 2
    checkpoint_every: Positive = 50
    learning: LearningConfig = LearningConfig()

    @model_validator(mode="after")
    def _distinct(self) -> TrainConfig:
        if len(set(self.primitives)) != len(self.primitives):
            raise ValueError("primitives: listed twice")
        return self


class EvalConfig(StrictModel):
    """An evaluation: each test case run ``runs_per_scene`` times greedily; a run ends when the
    scene is clear, after ``max_failures_in_row`` failed actions in a row, or after
    ``max_actions_per_object`` × the scene's objects actions."""

    kind: Literal["declutter"] = "declutter"
    cell: Path | None = None  # default: the policy's training cell
    objects: Path
    test_cases: list[Path] = Field(min_length=1)
    runs_per_scene: Positive = 10
    max_failures_in_row: Positive = 10
    max_actions_per_object: Positive = 3
    workers: Positive = 2
    seed: int = 0


def _resolve(base: Path, p: Path) -> Path:
    """A path of a config file: relative to the file, else a packaged one (``config/...``,
    as a trained model's ``train.yaml`` names them)."""
    if p.is_absolute():
        return p
    beside = base / p
    return beside.resolve() if beside.exists() else find_config(p).resolve()


def load_train_config(path: Path) -> TrainConfig:
    """A training file with its paths made absolute; ConfigError naming the file and field."""
    path = find_config(path)
    cfg = validate(TrainConfig, read_yaml(path), path)
    base = path.parent
    return cfg.model_copy(update={"cell": _resolve(base, cfg.cell), "objects": _resolve(base, cfg.objects)})


def load_eval_config(path: Path) -> EvalConfig:
    """An evaluation file with its paths made absolute; ConfigError naming the file and field."""
    path = find_config(path)
    cfg = validate(EvalConfig, read_yaml(path), path)
    base = path.parent
    return cfg.model_copy(
        update={
            "cell": None if cfg.cell is None else _resolve(base, cfg.cell),
            "objects": _resolve(base, cfg.objects),
            "test_cases": [_resolve(base, p) for p in cfg.test_cases],
        }
    )


def load_cell(path: Path) -> DeclutterCellSpec:
    """A declutter cell file; ConfigError naming the file and field."""
    path = find_config(path)
    return validate(DeclutterCellSpec, read_yaml(path), path)


def dump_yaml(model: StrictModel) -> str:
    """A config as YAML (paths as strings)."""
    return yaml.safe_dump(model.model_dump(mode="json"), sort_keys=False)


class DeclutterCellFile(DeclutterCellSpec):
    """A declutter cell file: the cell's physical description plus how its processes meet on zenoh."""

    cell_id: Annotated[str, Field(pattern=r"^[A-Za-z0-9_\-]+$")] = "declutter1"
    zenoh: ZenohSettings = ZenohSettings()


def load_cell_file(path: Path) -> DeclutterCellFile:
    """A declutter cell file with its zenoh settings; ConfigError naming the file and field."""
    path = find_config(path)
    return validate(DeclutterCellFile, read_yaml(path), path)


class DeclutterTask(StrictModel):
    """A served decluttering task (``config/tasks/declutter.yaml``): the cell (relative to the
    file), the policy (a ``model.pt``, from the working directory or the package), where run
    folders go and a time limit for an order."""

    kind: Literal["declutter"]
    cell: Path
    policy: Path
    runs_dir: str = "runs"
    time_limit_s: Annotated[float, Field(gt=0.0)] = 900.0


class DeclutterRequest(StrictModel):
    """What ``start`` asks: at most ``max_actions`` actions, ending after
    ``max_failures_in_row`` that took nothing."""

    max_actions: Annotated[int, Field(ge=1, le=200)] = 30
    max_failures_in_row: Annotated[int, Field(ge=1, le=50)] = 10


class DeclutterOrderConfig(StrictModel):
    """The ``start`` payload of a declutter service: ``{"order": {"max_actions"?, "max_failures_in_row"?}}``."""

    order: DeclutterRequest
