"""The package as a user installs it: one import name (``scoopcell``), configs that ship inside
it, every imported package declared, the real drivers free of the simulation, and no function
outside tests longer than 80 lines."""

from __future__ import annotations

import ast
import json
import subprocess
import sys
import tomllib
from importlib.metadata import packages_distributions
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
ROOMS = ("app", "behaviors", "vision", "devices", "sim_cell", "planners")
PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())
# Distributions whose metadata does not list their modules (cmeel's prefix, compiled modules).
PROVIDED_BY = {
    "pinocchio": "pin",
    "coal": "coal",
    "eigenpy": "eigenpy",
    "rtde_control": "ur-rtde",
    "rtde_receive": "ur-rtde",
    "ruckig": "ruckig",
    "manifold3d": "manifold3d",  # a compiled module its wheel does not list by name
}


def _python(code: str, cwd: Path) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, capture_output=True, text=True, timeout=120)


def test_the_packages_listed_in_pyproject_are_the_tree() -> None:
    tree = {"scoopcell"} | {
        "scoopcell." + ".".join(p.parent.relative_to(ROOT).parts)
        for room in ROOMS
        for p in (ROOT / room).rglob("__init__.py")
    }
    assert set(PYPROJECT["tool"]["setuptools"]["packages"]) == tree


def test_every_imported_package_is_declared() -> None:
    declared = {
        d.split("[")[0].split("=")[0].split(">")[0].split("<")[0].strip().lower()
        for d in [
            *PYPROJECT["project"]["dependencies"],
            *PYPROJECT["project"]["optional-dependencies"]["ray"],
            *PYPROJECT["project"]["optional-dependencies"]["viewer"],
        ]
    }
    dists = packages_distributions()
    missing = {}
    for room in ROOMS:
        for path in (ROOT / room).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                names = (
                    [a.name for a in node.names]
                    if isinstance(node, ast.Import)
                    else [node.module]
                    if isinstance(node, ast.ImportFrom) and node.level == 0 and node.module
                    else []
                )
                for n in names:
                    top = n.split(".")[0]
                    if top in sys.stdlib_module_names or top == "scoopcell":
                        continue
                    owners = {d.lower() for d in dists.get(top, [])} | {PROVIDED_BY.get(top, "")}
                    if not owners & declared:
                        missing[top] = str(path.relative_to(ROOT))
    assert missing == {}, f"imported but not declared in pyproject.toml: {missing}"


def test_from_outside_the_repository_scoopcell_imports_and_runs_and_app_does_not(tmp_path: Path) -> None:
    assert _python("import scoopcell", tmp_path).returncode == 0
    bad = _python("import app", tmp_path)
    assert bad.returncode != 0 and "No module named 'app'" in bad.stderr
    scoopcell = Path(sys.executable).with_name("scoopcell")
    version = subprocess.run([scoopcell, "--version"], cwd=tmp_path, capture_output=True, text=True)
    assert version.returncode == 0 and version.stdout.startswith("scoopcell ")
    run = subprocess.run(
        [scoopcell, "run", "--json", "--quiet"], cwd=tmp_path, capture_output=True, text=True, timeout=300
    )
    assert run.returncode == 0, run.stderr[-2000:]
    summary = json.loads(run.stdout)
    assert summary["success"] and (tmp_path / "runs" / summary["run_id"] / "events.jsonl").exists()


def test_the_real_drivers_do_not_load_the_simulation(tmp_path: Path) -> None:
    code = (
        "import sys\n"
        "import scoopcell.app.services.device_process as d\n"
        "import scoopcell.devices.ur.rtde_arm, scoopcell.devices.kuka.sunrise_arm\n"
        "import scoopcell.devices.dynamixel.dsg_gripper, scoopcell.devices.dynamixel.ssg_hand\n"
        "import scoopcell.devices.esp32_camera, scoopcell.devices.ati_netft\n"
        "print(sorted(m for m in sys.modules if m.startswith(('pybullet', 'scoopcell.sim_cell'))))\n"
    )
    out = _python(code, tmp_path)
    assert out.returncode == 0, out.stderr
    assert out.stdout.strip() == "[]"


def test_no_function_outside_tests_is_longer_than_80_lines() -> None:
    long = []
    for room in ROOMS:
        for path in (ROOT / room).rglob("*.py"):
            for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
                if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                    n = (node.end_lineno or node.lineno) - node.lineno + 1
                    if n > 80:
                        long.append(f"{path.relative_to(ROOT)}:{node.lineno} {node.name} ({n} lines)")
    assert long == []
