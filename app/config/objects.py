"""Reading an objects file (``config/objects/*.yaml``, see ``planners.objects``): every entry
checked, meshes read relative to the file; a bad file is a ConfigError naming file and field.
"""

from __future__ import annotations

from functools import lru_cache
from pathlib import Path

from scoopcell.app.config.kinds import find_config
from scoopcell.app.config.loading import ConfigError, read_yaml, validate
from scoopcell.planners.objects import GraspObject, ObjectsFile, ObjectsFileError, build_object

DEFAULT_OBJECTS_FILE = Path("config/objects/table_3_3.yaml")  # thesis Table 3.3


@lru_cache(maxsize=8)
def _load_cached(path: Path, mtime_ns: int) -> dict[str, GraspObject]:
    spec = validate(ObjectsFile, read_yaml(path), path)
    out: dict[str, GraspObject] = {}
    for i, e in enumerate(spec.objects):
        try:
            out[e.name] = build_object(e, path.parent, f"{path}: objects[{i}] ({e.name})")
        except ObjectsFileError as err:
            raise ConfigError(str(err)) from None
    return out


def load_object_set(path: Path | str | None = None) -> dict[str, GraspObject]:
    """The objects of ``path`` (default: Table 3.3's file) by name, in the file's order; read
    once per process while the file is unchanged."""
    p = find_config(Path(path) if path is not None else DEFAULT_OBJECTS_FILE).resolve()
    if not p.is_file():
        raise ConfigError(f"{p}: no such objects file")
    return dict(_load_cached(p, p.stat().st_mtime_ns))


def pick_objects(objects: dict[str, GraspObject], names: list[str] | None, where: str) -> list[str]:
    """``names`` checked against ``objects`` (all of them when ``names`` is None or empty);
    ConfigError naming ``where`` and the known names for an unknown one."""
    if not names:
        return list(objects)
    unknown = [n for n in names if n not in objects]
    if unknown:
        raise ConfigError(f"{where}: unknown object {unknown[0]!r} (known: {', '.join(objects)})")
    return list(names)
