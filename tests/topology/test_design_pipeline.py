"""The topology command's stages as a user runs them: a force-sensed grasp in the simulated
SSG cell records the scoop's forces and resumes instead of re-running; the analysis of a
campaign folder finds its clusters, optimises the plate and writes a closed STL, reusing each
cached stage on a second run; a malformed design file is refused naming its field."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from scoopcell.app.scoop_grasp.force_campaign import ForceCampaignPlan, load_trial, run_force_campaign
from scoopcell.app.topology.config import TopologyConfig
from scoopcell.app.topology.pipeline import design_topology
from scoopcell.planners.contact_grid import ForceGrid
from scoopcell.planners.topology.scoop_plate import ScoopPlate
from tests.conftest import ROOT, run_cli


@pytest.mark.integration
def test_a_sensed_grasp_records_the_scoop_forces_and_a_rerun_resumes(tmp_path: Path) -> None:
    """An apple scooped from the table: the grid records from the first contact at 10 Hz, the
    object's weight shows on the scoop while it is carried, the support rule judges it held,
    and running the campaign again re-runs nothing."""
    plan = ForceCampaignPlan(
        cell_path=str(ROOT / "config/cells/ssg_ur5.yaml"),
        objects_path=str(ROOT / "config/objects/ycb_like.yaml"),
        objects=("apple",),
        orientations=1,
        # Seed 3's apple rolled off the scoop's side during the slide once contacts kept their
        # friction anchors (seeds 1, 2 and 4-7 held); the test needs a held grasp to record.
        seed=4,
    )
    (result,) = run_force_campaign(plan, tmp_path, workers=1, quiet=True)
    assert result.success and result.held_at_dropoff, result
    _, arrays = load_trial(tmp_path, 0)
    times, maps = arrays["times_s"], arrays["object_maps_n"]
    assert len(times) == result.samples > 20
    assert np.allclose(np.diff(times), 0.1, atol=0.011)
    assert maps.shape[1:] == (9, 7) and (maps >= 0).all()
    totals = maps.reshape(len(maps), -1).sum(axis=1)
    assert totals[0] > 0.0  # recording starts at the first contact
    assert np.median(totals[totals > 0]) > 0.068 * 9.81 * 0.5  # at least half the apple's weight on the scoop
    before = (tmp_path / "trials" / "0000.json").stat().st_mtime_ns
    (again,) = run_force_campaign(plan, tmp_path, workers=1, quiet=True)
    assert again == result and (tmp_path / "trials" / "0000.json").stat().st_mtime_ns == before


def _write_trial(folder: Path, index: int, success: bool, xy_path: np.ndarray, grid: ForceGrid) -> None:
    maps = np.zeros((len(xy_path), grid.rows, grid.cols))
    for t, (x, y) in enumerate(xy_path):
        r, c = grid.cell_of(np.array([x]), np.array([y]))
        maps[t, r[0], c[0]] = 3.0
    np.savez(
        folder / f"{index:04d}.npz",
        times_s=np.arange(len(maps)) * 0.1,
        object_maps_n=maps,
        finger_maps_n=np.zeros_like(maps),
    )
    (folder / f"{index:04d}.json").write_text(json.dumps({"index": index, "success": success}))


def test_analysis_finds_the_campaigns_clusters_and_writes_a_closed_stl(tmp_path: Path) -> None:
    """Successes settling mid-plate near the tip or the palm, failures slipping to the side
    edges: two success clusters loaded, the failures' edges fixed, an STL of half the plate;
    a second run reuses the analysis and the optimisation."""
    grid = ForceGrid()
    trials = tmp_path / "campaign" / "trials"
    trials.mkdir(parents=True)
    rng = np.random.default_rng(0)
    i = 0
    for y_end, n in ((0.08, 6), (0.02, 6)):
        for _ in range(n):
            T = int(rng.integers(15, 25))
            _write_trial(trials, i, True, np.stack([np.full(T, 0.035), np.linspace(0.05, y_end, T)], 1), grid)
            i += 1
    for x_end in (0.003, 0.067) * 3:
        T = int(rng.integers(15, 25))
        _write_trial(trials, i, False, np.stack([np.linspace(0.035, x_end, T), np.full(T, 0.015)], 1), grid)
        i += 1
    cfg = TopologyConfig.model_validate(
        {
            "kind": "topology",
            "cell": "x",
            "objects_file": "y",
            "simp": {"max_iterations": 30, "element_size_m": 0.005},
        }
    )
    plate = ScoopPlate(element_size_m=0.005, thickness_m=0.005)
    summary = design_topology(tmp_path / "campaign", tmp_path, cfg, plate)
    assert summary["success_clusters"]["k"] == 2
    ys = sorted(c["centre_y_m"] for c in summary["success_clusters"]["clusters"])
    assert ys[0] < 0.035 < ys[1]
    fixed_x = sorted(c["centre_x_m"] for c in summary["failure_clusters"]["clusters"])
    assert fixed_x[0] < 0.015 and fixed_x[-1] > 0.055
    assert summary["stl"]["watertight"]
    assert (
        0.4 < summary["stl"]["volume_m3"] / summary["stl"]["plate_volume_m3"] < 0.65
    )  # V* 0.5, cells at ≥ 0.5 kept
    for name in ("analysis.json", "simp.npz", "scoop_optimised.stl", "fig_7_3.png", "fig_7_4.png"):
        assert (tmp_path / name).stat().st_size > 0
    again = design_topology(tmp_path / "campaign", tmp_path, cfg, plate)
    assert again["cached"] == {"analysis": True, "simp": True}
    assert again["simp"] == summary["simp"]


def test_a_malformed_design_file_is_refused_naming_the_field(tmp_path: Path) -> None:
    bad = tmp_path / "bad.yaml"
    bad.write_text(
        "kind: topology\ncell: ../cells/ssg_ur5.yaml\nobjects_file: x.yaml\nsimp: {volume_fraction: 1.5}\n"
    )
    r = run_cli("design", "topology", str(bad))
    assert r.returncode == 2 and "simp.volume_fraction" in r.stderr, r.stderr


@pytest.mark.integration
def test_table_7_2_trials_run_both_scoops_from_a_design_folder(tmp_path: Path) -> None:
    """The Table 7.2 trials file mounts the design folder's original and optimal scoops and
    reports both, per object, with the thesis beside; without a design folder it says what to run."""
    design = tmp_path / "design"
    test_analysis_finds_the_campaigns_clusters_and_writes_a_closed_stl(design)
    trials = tmp_path / "t.yaml"
    trials.write_text(
        f"kind: topology\ncell: {ROOT}/config/cells/ssg_ur5.yaml\nobjects_file: {ROOT}/config/objects/topology_test.yaml\n"
        f"objects: [apple]\ndesign_dir: {design}\nmaps_dir: {tmp_path / 'maps'}\ntrials_per_condition: 1\nseed: 3\n"
    )
    r = run_cli("trials", str(trials), "--json", "--workers", "1", "--quiet", "--out", str(tmp_path / "out"))
    assert r.returncode == 0, r.stderr
    summary = json.loads(r.stdout)
    assert summary["original"]["trials"] == summary["optimal"]["trials"] == 1
    assert set(summary["per_object"]["apple"]) == {"original", "optimal"}
    assert "189/300" in (tmp_path / "out" / "results.md").read_text()
    assert (
        len(list((tmp_path / "maps" / "seed3").glob("*/trials/*.npz"))) == 2
    )  # each trial's force maps kept
    r = run_cli("trials", str(trials), "--record")
    assert r.returncode == 2 and "do not record" in r.stderr
    missing = tmp_path / "m.yaml"
    missing.write_text(trials.read_text().replace(str(design), str(tmp_path / "nowhere")))
    r = run_cli("trials", str(missing))
    assert r.returncode == 2 and "scoopcell design topology" in r.stderr
