"""Loading and validating YAML configuration: cell files and item files.

Every file is checked completely before anything starts. A bad file raises ConfigError with
the file and the field named.
"""

from __future__ import annotations

import difflib
import types
import typing
from pathlib import Path
from typing import Annotated, Any, Literal, TypeVar

import yaml
from pydantic import BaseModel, Field, ValidationError, model_validator

from scoopcell.app.config.devices import DevicesConfig
from scoopcell.behaviors.autonomy import Autonomy, AutonomyPolicy
from scoopcell.devices.zenoh_config import ZenohSettings
from scoopcell.planners.specs import StrictModel
from scoopcell.planners.tray.cell_spec import CellSpec, ItemCatalogue

M = TypeVar("M", bound=BaseModel)


class ConfigError(ValueError):
    """A configuration file is missing, unreadable or invalid; the message names file and field."""


def _field_path(loc: tuple[Any, ...]) -> str:
    out = ""
    for part in loc:
        if isinstance(part, int):
            out += f"[{part}]"
        else:
            out += ("." if out else "") + str(part)
    return out or "(top level)"


def _unwrap(tp: Any) -> list[Any]:
    """The types an annotation may hold: Optional, unions and Annotated taken apart."""
    origin = typing.get_origin(tp)
    if origin is typing.Annotated:
        return _unwrap(typing.get_args(tp)[0])
    if origin in (typing.Union, types.UnionType):
        return [t for a in typing.get_args(tp) for t in _unwrap(a)]
    return [tp]


def _step(tps: list[Any], part: str | int) -> list[Any]:
    """The types one step of an error's location further in (a field, a list item, a dict value;
    a discriminated union's tag stays where it is)."""
    out: list[Any] = []
    for tp in tps:
        if isinstance(tp, type) and issubclass(tp, BaseModel):
            if isinstance(part, str) and part in tp.model_fields:
                out += _unwrap(tp.model_fields[part].annotation)
            elif isinstance(part, str):
                out.append(tp)  # a union's tag in the location
        elif typing.get_origin(tp) in (list, tuple, set, frozenset) and typing.get_args(tp):
            out += _unwrap(typing.get_args(tp)[0])
        elif typing.get_origin(tp) is dict and typing.get_args(tp):
            out += _unwrap(typing.get_args(tp)[1])
    return out


def known_keys(model: type[BaseModel], parent_loc: tuple[Any, ...]) -> set[str]:
    """The keys a mapping at ``parent_loc`` of ``model``'s data may have (every member's, for a
    union); empty when the location cannot be followed."""
    tps: list[Any] = [model]
    for part in parent_loc:
        tps = _step(tps, part)
    return {
        name for tp in tps if isinstance(tp, type) and issubclass(tp, BaseModel) for name in tp.model_fields
    }


def unknown_key_message(model: type[BaseModel], loc: tuple[Any, ...]) -> str:
    """ "unknown field", with the closest valid key at that place when one is close."""
    key = str(loc[-1]) if loc else ""
    close = difflib.get_close_matches(key, sorted(known_keys(model, loc[:-1])), n=1, cutoff=0.6)
    return "unknown field" + (f" (did you mean {close[0]!r}?)" if close else "")


def read_yaml(path: Path) -> Any:
    """Parse a YAML file; ConfigError if it is missing or not YAML."""
    try:
        text = path.read_text(encoding="utf-8")
    except OSError as e:
        raise ConfigError(f"{path}: cannot read: {e.strerror or e}") from e
    try:
        return yaml.safe_load(text)
    except yaml.YAMLError as e:
        raise ConfigError(f"{path}: not valid YAML: {e}") from e


def validate(model: type[M], data: Any, path: Path) -> M:
    """Validate ``data`` against ``model``; ConfigError naming every bad field otherwise."""
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level, got {type(data).__name__}")
    try:
        return model.model_validate(data)
    except ValidationError as e:
        lines = []
        for err in e.errors():
            msg = err["msg"]
            if err["type"] == "extra_forbidden":
                msg = unknown_key_message(model, tuple(err["loc"]))
            lines.append(f"{path}: field {_field_path(tuple(err['loc']))}: {msg}")
        raise ConfigError("\n".join(lines)) from None


class CellFile(CellSpec):
    """A cell file: the cell's physical description plus how its processes meet on zenoh."""

    kind: Literal["tray"]
    cell_id: Annotated[str, Field(pattern=r"^[A-Za-z0-9_\-]+$")] = "cell1"
    zenoh: ZenohSettings = ZenohSettings()
    devices: DevicesConfig = DevicesConfig()


def load_cell(path: Path) -> CellFile:
    """Load and validate a cell file."""
    return validate(CellFile, read_yaml(path), path)


def load_items(path: Path) -> ItemCatalogue:
    """Load and validate an items file."""
    return validate(ItemCatalogue, read_yaml(path), path)


AutonomyName = Literal["off", "low", "high", "full"]


class AutonomyConfig(StrictModel):
    """Operator gates (FlexBE's autonomy levels): the cell runs at ``level``; a transition whose
    required level (``require``: ``"state.outcome"`` or ``"state"`` → level; others ``off``) is
    not below it waits for an operator's ``confirm``. The default, ``full`` with nothing
    required, never waits."""

    level: AutonomyName = "full"
    require: dict[str, AutonomyName] = Field(default_factory=dict)

    @model_validator(mode="after")
    def _known_transitions(self) -> AutonomyConfig:
        from scoopcell.behaviors.tray.machine import TRAY_MACHINE, outcomes_from

        states = TRAY_MACHINE["states"]
        for key in self.require:
            state, _, outcome = key.partition(".")
            if state not in states:
                raise ValueError(f"require: unknown state {state!r} (states: {', '.join(states)})")
            if outcome and outcome not in outcomes_from(state):
                raise ValueError(
                    f"require: {state} has no outcome {outcome!r} (outcomes: {', '.join(outcomes_from(state))})"
                )
        return self

    def policy(self) -> AutonomyPolicy:
        """The behaviors' view of this config."""
        return AutonomyPolicy(Autonomy[self.level], {k: Autonomy[v] for k, v in self.require.items()})
