"""Which system a configuration file belongs to: its one ``kind:`` field, and where a config
path given on the command line is found (the working directory first, then the configs that
ship inside the package, so ``scoopcell run`` works from any directory)."""

from __future__ import annotations

from pathlib import Path
from typing import Literal, get_args

from scoopcell.app.config.loading import ConfigError, read_yaml

SystemKind = Literal["tray", "scoop_grasp", "topology", "scoop_design", "primitives", "declutter"]
SYSTEM_KINDS: tuple[str, ...] = get_args(SystemKind)
# The package's root: the repository in a checkout, site-packages/scoopcell when installed.
PACKAGE_ROOT = Path(__file__).resolve().parents[2]


def find_config(path: Path) -> Path:
    """``path`` itself when it exists; else, for a relative path, the packaged file of that
    name (``config/tasks/tray_assembly.yaml`` from any directory); else ``path`` unchanged, so
    the error that follows names what was asked for."""
    if path.exists() or path.is_absolute():
        return path
    packaged = PACKAGE_ROOT / path
    return packaged if packaged.exists() else path


def read_kind(path: Path) -> str:
    """The ``kind:`` of a task, trials or cell file: one of ``SYSTEM_KINDS``; ConfigError
    naming the file and the field when it is missing or unknown."""
    data = read_yaml(path)
    if not isinstance(data, dict):
        raise ConfigError(f"{path}: expected a mapping at the top level")
    kind = data.get("kind")
    if kind is None:
        raise ConfigError(f"{path}: field kind: missing (one of {', '.join(SYSTEM_KINDS)})")
    if kind not in SYSTEM_KINDS:
        raise ConfigError(f"{path}: field kind: unknown system {kind!r} (one of {', '.join(SYSTEM_KINDS)})")
    return str(kind)
