"""Configuration is validated before anything starts, with the file and field named."""

from __future__ import annotations

import re
from pathlib import Path

import pytest
import yaml

from scoopcell.app.config.loading import ConfigError, load_cell, load_items
from scoopcell.app.tray.task import load_task
from scoopcell.sim_cell.tray.world import SimWorld
from tests.conftest import CELL_FILE, ITEMS_FILE, ROOT, run_cli

TASK_FILE = ROOT / "config" / "tasks" / "tray_assembly.yaml"


def _write(tmp: Path, name: str, data: object) -> Path:
    p = tmp / name
    p.write_text(yaml.safe_dump(data), encoding="utf-8")
    return p


def _cell_data() -> dict:
    return yaml.safe_load(CELL_FILE.read_text())


def _items_data() -> dict:
    return yaml.safe_load(ITEMS_FILE.read_text())


def test_default_configs_load() -> None:
    cell = load_cell(CELL_FILE)
    items = load_items(ITEMS_FILE)
    assert sorted(items.items) == ["carrot", "cookie", "meatball", "sausage", "zucchini"]
    assert {c.role for c in cell.containers} == {"source", "target"}
    assert abs(cell.gripper.scoop_width_m * cell.gripper.scoop_depth_m - 0.006) < 1e-9  # 60 cm² per scoop
    task = load_task(TASK_FILE)
    assert {o.target for o in task.task.order} == {"plate", "bowl", "glass"}
    assert task.task.source_of("meatball") == "bin_table"


@pytest.mark.parametrize(
    ("mutate", "field"),
    [
        (lambda d: d["arm"].update(colour="red"), "arm.colour"),  # unknown key
        (lambda d: d["gripper"].update(pipe_length_m="long"), "gripper.pipe_length_m"),  # wrong type
        (lambda d: d.pop("safety"), "safety"),  # missing field
        (lambda d: d["sim"].update(solver_iterations=0), "sim.solver_iterations"),  # out of range
        (lambda d: d["containers"][0].update(wall_height_m=-0.1), "containers[0].wall_height_m"),
        (lambda d: d["safety"]["max_joint_speed_rad_s"].pop(), "safety"),  # inconsistent lengths
    ],
)
def test_bad_cell_file_names_file_and_field(tmp_path: Path, mutate, field: str) -> None:
    data = _cell_data()
    mutate(data)
    path = _write(tmp_path, "cell.yaml", data)
    with pytest.raises(ConfigError) as e:
        load_cell(path)
    assert str(path) in str(e.value)
    assert f"field {field}" in str(e.value)


def test_bad_item_names_item_field(tmp_path: Path) -> None:
    data = _items_data()
    data["items"]["meatball"]["mass_kg"] = 5.0
    del data["items"]["cookie"]["thickness_m"]
    path = _write(tmp_path, "items.yaml", data)
    with pytest.raises(ConfigError) as e:
        load_items(path)
    assert "field items.meatball.mass_kg" in str(e.value)
    assert "items.cookie" in str(e.value) and "thickness_m" in str(e.value)


def test_task_with_unknown_item_or_container_is_refused(tmp_path: Path) -> None:
    base = yaml.safe_load(TASK_FILE.read_text())
    base["cell"] = str(CELL_FILE)
    base["items"] = str(ITEMS_FILE)
    cases = [
        ({"order": [{"item": "meatbal", "count": 1, "target": "plate"}]}, "field order[0].item: unknown item 'meatbal'"),
        ({"order": [{"item": "meatball", "count": 1, "target": "fridge"}]}, "field order[0].target: unknown container 'fridge'"),
        ({"order": [{"item": "meatball", "count": 1, "target": "bin_table"}]}, "container 'bin_table' is a source"),
        ({"order": [{"item": "carrot", "count": 1, "target": "plate"}]}, "no source container holds 'carrot'"),
        ({"order": [{"item": "meatball", "count": 9, "target": "plate"}]}, "wants 9 meatball but the sources hold 3"),
        ({"sources": {"plate": {"item": "meatball", "count": 3}}}, "field sources.plate: container 'plate' is a target"),
    ]  # fmt: skip
    for i, (change, needle) in enumerate(cases):
        path = _write(tmp_path, f"task_{i}.yaml", {**base, **change})
        with pytest.raises(ConfigError, match=re.escape(needle)):
            load_task(path)


def test_cli_exits_2_and_names_the_field(tmp_path: Path) -> None:
    data = yaml.safe_load(TASK_FILE.read_text())
    data.update(cell=str(CELL_FILE), items=str(ITEMS_FILE), seed=-3)
    path = _write(tmp_path, "task.yaml", data)
    r = run_cli("run", str(path))
    assert r.returncode == 2
    assert "field seed" in r.stderr and str(path) in r.stderr
    r = run_cli("run", str(tmp_path / "missing.yaml"))
    assert r.returncode == 2 and "cannot read" in r.stderr
    (tmp_path / "broken.yaml").write_text("task: [unclosed\n")
    r = run_cli("run", str(tmp_path / "broken.yaml"))
    assert r.returncode == 2 and "not valid YAML" in r.stderr


def test_new_item_and_moved_shelf_need_only_config(tmp_path: Path) -> None:
    items = _items_data()
    items["items"]["olive"] = {
        "shape": "sphere",
        "radius_m": 0.01,
        "mass_kg": 0.004,
        "lateral_friction": 0.4,
        "compliance": {"contact_stiffness_n_m": 4000.0, "contact_damping_n_s_m": 20.0, "damage_force_n": 8.0},
        "colour_rgb": [40, 60, 20],
    }
    cell = _cell_data()
    cell["furniture"][1]["pose"]["xyz_m"] = [0.10, 0.60, 0.20]
    cell["containers"].append(
        {
            "name": "cup",
            "kind": "glass",
            "role": "target",
            "pose": {"xyz_m": [0.3, 0.4, 0.004]},
            "inner_diameter_m": 0.05,
            "top_diameter_m": 0.06,
            "wall_height_m": 0.06,
        }
    )
    c = load_cell(_write(tmp_path, "cell.yaml", cell))
    it = load_items(_write(tmp_path, "items.yaml", items))
    world = SimWorld(c, it, cache_dir=tmp_path / "models")
    try:
        assert "cup" in world.containers
        shelf_pos = world.bc.getBasePositionAndOrientation(world.furniture["shelf_low"])[0]
        assert shelf_pos == pytest.approx((0.10, 0.60, 0.20))
        olive = world.spawn("olive", (0.3, 0.4), 0.004, 0.0)
        world.advance(0.5)
        # The olive came to rest on the cup's floor, at its radius above it.
        assert world.item_position(olive)[2] == pytest.approx(0.004 + 0.01, abs=0.002)
        assert world.bc.getDynamicsInfo(olive.body, -1)[0] == pytest.approx(0.004)
    finally:
        world.close()


@pytest.mark.parametrize(
    ("where", "typo", "fix"),
    [
        (
            "config/cells/dsg_ur5.yaml",
            "  pipe_length_m:",
            "gripper.pipe_lenght_m: unknown field (did you mean 'pipe_length_m'?)",
        ),
        (
            "config/cells/dsg_ur5.yaml",
            "  state_period_s:",
            "zenoh.state_perod_s: unknown field (did you mean 'state_period_s'?)",
        ),
    ],
)
def test_a_misspelt_key_is_refused_with_the_closest_valid_one(
    tmp_path: Path, where: str, typo: str, fix: str
) -> None:
    wrong = fix.split(":")[0].split(".")[-1]
    text = (ROOT / where).read_text().replace(typo, typo.replace(typo.strip(" :"), wrong), 1)
    bad = tmp_path / "cell.yaml"
    bad.write_text(text)
    with pytest.raises(ConfigError, match=re.escape(fix)):
        load_cell(bad)


def test_an_unknown_key_far_from_any_valid_one_gets_no_guess(tmp_path: Path) -> None:
    from scoopcell.app.config.objects import load_object_set

    bad = tmp_path / "objects.yaml"
    bad.write_text("objects:\n  - {name: ball, shape: sphere, radius_m: 0.03, mass_kg: 0.1, colour_xyz: 1}\n")
    with pytest.raises(ConfigError) as e:
        load_object_set(bad)
    assert "colour_xyz: unknown field" in str(e.value) and "did you mean" not in str(e.value)
