"""The rooms of ARCHITECTURE.md import only in the allowed direction."""

from __future__ import annotations

import ast
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ROOMS = ("app", "behaviors", "vision", "devices", "sim_cell", "planners")
# Which rooms each room may import (besides itself and third-party packages).
ALLOWED: dict[str, set[str]] = {
    "app": set(ROOMS),
    "behaviors": {"planners", "vision", "devices"},
    "vision": set(),
    "devices": {"planners", "vision"},  # drivers may use pure maths (camera calibration files)
    "sim_cell": {"devices", "planners"},
    "planners": set(),
}


def imported_rooms(source: str) -> set[str]:
    """The top-level scoopcell rooms a module's source imports."""
    found: set[str] = set()
    for node in ast.walk(ast.parse(source)):
        if isinstance(node, ast.Import):
            names = [a.name for a in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            names = [node.module]
        else:
            continue
        for n in names:
            top = n.split(".")[0]
            if top in ROOMS:
                found.add(top)
    return found


def violations() -> list[str]:
    out = []
    for room in ROOMS:
        for path in sorted((ROOT / room).rglob("*.py")):
            for other in imported_rooms(path.read_text(encoding="utf-8")) - ALLOWED[room] - {room}:
                out.append(f"{path.relative_to(ROOT)} imports {other}")
    return out


def test_rooms_import_only_downward() -> None:
    assert violations() == []


def test_checker_catches_a_wrong_way_import() -> None:
    src = "import numpy\nfrom devices.interfaces import Arm\nimport app.cli\n"
    assert imported_rooms(src) == {"devices", "app"}
    assert imported_rooms(src) - ALLOWED["planners"] == {"devices", "app"}
