"""The rooms of ARCHITECTURE.md import only in the allowed direction, and a system's
sub-package imports no other system's."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = "scoopcell"
ROOMS = ("app", "behaviors", "vision", "devices", "sim_cell", "planners")
SYSTEMS = ("tray", "scoop_grasp", "primitives", "declutter", "scoop_design", "topology")
# Which rooms each room may import (besides itself and third-party packages).
ALLOWED: dict[str, set[str]] = {
    "app": set(ROOMS),
    "behaviors": {"planners", "vision", "devices"},
    "vision": set(),
    "devices": {"planners", "vision"},  # drivers may use pure maths (camera calibration files)
    "sim_cell": {"devices", "planners"},
    "planners": set(),
}
# Generic code that knows no system: every room's root and grippers/, except app's command
# line, services and config (the composition root, which names the systems it runs).
COMPOSITION = ("app.cli", "app.services", "app.config")


def imported_modules(source: str) -> set[str]:
    """The scoopcell modules (dotted, without the package prefix) a module's source imports."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module, *(f"{node.module}.{a.name}" for a in node.names)]
        else:
            continue
        for n in names:
            parts = n.split(".")
            if parts[0] == PACKAGE and len(parts) > 1 and parts[1] in ROOMS:
                found.add(".".join(parts[1:]))
    return found


def imported_rooms(source: str) -> set[str]:
    """The top-level rooms a module's source imports."""
    return {m.split(".")[0] for m in imported_modules(source)}


def system_of(module: str) -> str | None:
    """The system sub-package a dotted module (``room.system.…``) lies in, if any."""
    parts = module.split(".")
    return parts[1] if len(parts) > 2 and parts[1] in SYSTEMS else None


def module_name(path: Path) -> str:
    rel = path.relative_to(ROOT).with_suffix("")
    parts = rel.parts[:-1] if rel.name == "__init__" else rel.parts
    return ".".join(parts)


def violations() -> list[str]:
    out = []
    for room in ROOMS:
        for path in sorted((ROOT / room).rglob("*.py")):
            here = module_name(path)
            mods = imported_modules(path.read_text(encoding="utf-8"))
            for other in {m.split(".")[0] for m in mods} - ALLOWED[room] - {room}:
                out.append(f"{here} imports the {other} room")
            mine = system_of(here)
            generic = mine is None and not here.startswith(COMPOSITION)
            for m in mods:
                theirs = system_of(m)
                if theirs is None or theirs == mine:
                    continue
                if mine is not None:
                    out.append(f"{here} (system {mine}) imports {m} of system {theirs}")
                elif generic:
                    out.append(f"{here} (generic) imports {m} of system {theirs}")
    return sorted(set(out))


def test_rooms_import_only_downward_and_systems_stay_apart() -> None:
    assert violations() == []


def test_the_checker_catches_wrong_way_and_cross_system_imports() -> None:
    src = "import numpy\nfrom scoopcell.devices.interfaces import Arm\nimport scoopcell.app.cli\n"
    assert imported_rooms(src) == {"devices", "app"}
    assert imported_rooms(src) - ALLOWED["planners"] == {"devices", "app"}
    cross = "from scoopcell.planners.tray import cell_spec\nfrom scoopcell.behaviors.scoop_grasp.machine import STATES\n"
    mods = imported_modules(cross)
    assert {system_of(m) for m in mods} - {None} == {"tray", "scoop_grasp"}
    assert system_of("behaviors.cell_machine") is None and system_of("sim_cell.tray.world") == "tray"


def test_every_system_sub_package_is_known() -> None:
    """A new sub-package in a room is either a system, grippers, or a role of app's root."""
    roles = {"grippers", "cli", "config", "runs", "campaigns", "services", "learning", "panel"}
    for room in ROOMS:
        for d in (ROOT / room).iterdir():
            if (d / "__init__.py").exists() and room not in ("devices",):
                assert d.name in SYSTEMS or d.name in roles, f"{room}/{d.name} is neither a system nor a role"
