"""Tray task files: the cell, the items, the order, what the sources hold, autonomy and retries."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import Field, model_validator

from scoopcell.app.config.loading import (
    AutonomyConfig,
    CellFile,
    ConfigError,
    load_cell,
    load_items,
    read_yaml,
    validate,
)
from scoopcell.planners.specs import StrictModel
from scoopcell.planners.tray.cell_spec import CellSpec, ItemCatalogue

SIM_LAYOUTS = {
    "free": ("free_n1", 1),
    "wall": ("constrained_n1", 1),
    "target": ("target_n1", 3),
    "cluster": ("free_n3", 3),
}


class SourceFill(StrictModel):
    """What a source container holds at the start. In simulation ``layout`` says how it is
    spawned: ``scattered`` (apart, anywhere on the floor), or one of the pick conditions of
    Table 8.1 — ``free`` (one item clear of the walls), ``wall`` (one item by a wall),
    ``target`` (three, one to be separated), ``cluster`` (three close together)."""

    item: str
    count: Annotated[int, Field(ge=0, le=20)]
    layout: Literal["scattered", "free", "wall", "target", "cluster"] = "scattered"

    @model_validator(mode="after")
    def _count_fits_layout(self) -> SourceFill:
        if self.layout != "scattered" and self.count != SIM_LAYOUTS[self.layout][1]:
            raise ValueError(
                f"layout {self.layout!r} holds {SIM_LAYOUTS[self.layout][1]} items, not {self.count}"
            )
        return self


class OrderLineConfig(StrictModel):
    """One line of a tray order: ``count`` of ``item`` into ``target``; ``per_grasp`` items
    may be taken in one grasp (strategy (iv)); the source is the container holding the item."""

    item: str
    count: Annotated[int, Field(ge=1, le=20)]
    target: str
    per_grasp: Annotated[int, Field(ge=1, le=5)] = 1


class TrayTask(StrictModel):
    """A tray-assembly task: the cell, the items, what the sources hold and the tray order."""

    kind: Literal["tray"]
    cell: str
    items: str
    seed: Annotated[int, Field(ge=0)] = 0
    runs_dir: str = "runs"
    retries: Annotated[int, Field(ge=0, le=10)] = 2
    autonomy: AutonomyConfig = AutonomyConfig()
    sources: dict[str, SourceFill]
    order: Annotated[list[OrderLineConfig], Field(min_length=1, max_length=50)]

    def source_of(self, item: str) -> str:
        """The source container that holds ``item`` (the first, in file order)."""
        for name, fill in self.sources.items():
            if fill.item == item and fill.count > 0:
                return name
        raise KeyError(item)


@dataclass(frozen=True)
class ResolvedTask:
    """A task with its cell and items loaded and cross-checked; paths made absolute."""

    path: Path
    task: TrayTask
    cell: CellFile
    items: ItemCatalogue
    cell_path: Path
    items_path: Path

    def as_dict(self) -> dict[str, Any]:
        """The fully resolved configuration, as written into a run folder."""
        return {
            "task": self.task.model_dump(mode="json"),
            "task_file": str(self.path),
            "cell_file": str(self.cell_path),
            "items_file": str(self.items_path),
            "cell": self.cell.model_dump(mode="json"),
            "items": self.items.model_dump(mode="json"),
        }


def check_order(task: TrayTask, cell: CellSpec, items: ItemCatalogue, where: str = "order") -> None:
    """Cross-check a task's sources and order against the cell and the items; ConfigError
    names the first field that does not fit."""
    names = {c.name: c for c in cell.containers}

    def container(field_name: str, name: str, role: str) -> None:
        if name not in names:
            raise ConfigError(
                f"{where}: field {field_name}: unknown container {name!r} (known: {sorted(names)})"
            )
        if names[name].role != role:
            raise ConfigError(
                f"{where}: field {field_name}: container {name!r} is a {names[name].role}, not a {role}"
            )

    for name, fill in task.sources.items():
        container(f"sources.{name}", name, "source")
        if fill.item not in items.items:
            raise ConfigError(
                f"{where}: field sources.{name}.item: unknown item {fill.item!r} (known: {sorted(items.items)})"
            )
    for i, line in enumerate(task.order):
        if line.item not in items.items:
            raise ConfigError(
                f"{where}: field order[{i}].item: unknown item {line.item!r} (known: {sorted(items.items)})"
            )
        container(f"order[{i}].target", line.target, "target")
        try:
            task.source_of(line.item)
        except KeyError:
            raise ConfigError(
                f"{where}: field order[{i}].item: no source container holds {line.item!r}"
            ) from None
        held = sum(f.count for f in task.sources.values() if f.item == line.item)
        wanted = sum(o.count for o in task.order if o.item == line.item)
        if wanted > held:
            raise ConfigError(
                f"{where}: field order[{i}].count: the order wants {wanted} {line.item} but the sources hold {held}"
            )


def load_task(path: Path, overrides: dict[str, Any] | None = None) -> ResolvedTask:
    """Load a task file, the cell and items files it names (relative to it), and check that the
    items and containers it names exist and fit (a source must be a source container)."""
    data = read_yaml(path)
    if isinstance(data, dict) and overrides:
        data = {**data, **{k: v for k, v in overrides.items() if v is not None}}
    task = validate(TrayTask, data, path)
    base = path.parent
    cell_path = (base / task.cell).resolve()
    items_path = (base / task.items).resolve()
    cell = load_cell(cell_path)
    items = load_items(items_path)
    check_order(task, cell, items, str(path))
    return ResolvedTask(
        path=path.resolve(), task=task, cell=cell, items=items, cell_path=cell_path, items_path=items_path
    )
