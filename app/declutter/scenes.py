"""Scenes for decluttering: test cases in the text layout of VPG's ``simulation/test-cases``
(one object a line: its name — VPG's mesh file —, colour r g b, position x y z in metres and
orientation as extrinsic x y z Euler angles in radians; ``#`` starts a comment), and seeded
random training scenes (which objects; VPG drops them at random poses)."""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path

import numpy as np

from scoopcell.planners.objects import GraspObject


@dataclass(frozen=True)
class PlacedEntry:
    """One object of a test case: its name, colour (r, g, b in [0, 1]), position (world, m)
    and orientation (extrinsic xyz Euler, rad)."""

    name: str
    rgb: tuple[float, float, float]
    position_m: tuple[float, float, float]
    euler_rad: tuple[float, float, float]


class TestCaseError(ValueError):
    """A malformed test-case file (the message names the file and line)."""


def read_test_case(path: Path, known: set[str] | None = None) -> list[PlacedEntry]:
    """The entries of a test-case file; TestCaseError naming the file and line on a bad line
    or (with ``known``) an object name that is not in the objects file."""
    out = []
    for k, raw in enumerate(Path(path).read_text().splitlines(), start=1):
        line = raw.split("#", 1)[0].strip()
        if not line:
            continue
        parts = line.split()
        if len(parts) != 10:
            raise TestCaseError(f"{path}:{k}: expected 'name r g b x y z rx ry rz', got {len(parts)} fields")
        try:
            v = [float(x) for x in parts[1:]]
        except ValueError as e:
            raise TestCaseError(f"{path}:{k}: {e}") from e
        if known is not None and parts[0] not in known:
            raise TestCaseError(f"{path}:{k}: unknown object {parts[0]!r}")
        out.append(PlacedEntry(parts[0], (v[0], v[1], v[2]), (v[3], v[4], v[5]), (v[6], v[7], v[8])))
    if not out:
        raise TestCaseError(f"{path}: no objects")
    return out


def write_test_case(path: Path, entries: list[PlacedEntry], comment: str = "") -> None:
    """Write a test-case file (one entry a line, VPG's layout with object names)."""
    lines = [f"# {c}" for c in comment.splitlines()] if comment else []
    for e in entries:
        nums = [*e.rgb, *e.position_m, *e.euler_rad]
        lines.append(" ".join([e.name, *(f"{x:.6f}" for x in nums)]))
    Path(path).write_text("\n".join(lines) + "\n")


def random_scene(
    objects: dict[str, GraspObject], names: list[str], count: int, rng: np.random.Generator
) -> list[GraspObject]:
    """``count`` distinct objects drawn from ``names`` (all of them when fewer)."""
    pick = rng.choice(len(names), size=min(count, len(names)), replace=False)
    return [objects[names[int(i)]] for i in pick]
