"""The SoftHand bench of Experiment 3: the bare hand's planner keeps the hand out of the wall,
a mounted scoop rests on its stop and swings only inward, and the top grasp runs end to end
from the trials command, with and without the scoop."""

from __future__ import annotations

import json
import math
from pathlib import Path

import numpy as np
import pybullet
import pytest

from scoopcell.app.cli.main import main
from scoopcell.app.config.objects import load_object_set
from scoopcell.app.scoop_design.bench_file import load_softhand_cell
from scoopcell.planners.grippers.scoop_part import ScoopParams
from scoopcell.planners.hand_closure import ConvexBody, digit_points
from scoopcell.planners.scoop_design.hand_pose import plan_bare
from scoopcell.sim_cell.scoop_design.softhand_bench import build_softhand_sim_cell
from tests.conftest import ROOT

CELL = ROOT / "config" / "cells" / "softhand_iiwa.yaml"
OBJECTS = ROOT / "config" / "objects" / "scoop_design_test.yaml"
SCOOP = ScoopParams(0.067, 0.002, 0.09, 0.06, math.radians(1.5))


@pytest.mark.parametrize("name", ["orange", "metal_mug", "brown_box", "plush"])
def test_the_bare_hands_pose_keeps_its_palm_and_open_digits_off_the_wall(name: str) -> None:
    cell = load_softhand_cell(CELL)
    hand = cell.gripper.top_grasp_hand()
    obj = load_object_set(OBJECTS)[name]
    hull = obj.mesh.convex_hull
    for k, wall_yaw in enumerate(np.linspace(0.0, 2 * math.pi, 5, endpoint=False)):
        u = np.array([math.cos(wall_yaw), math.sin(wall_yaw)])
        wall = float((np.asarray(hull.vertices)[:, :2] @ u).max()) + 0.001  # the object touches it
        plan = plan_bare(obj, hand, float(wall_yaw), seed=k)
        assert plan is not None and plan.gii > 0.0, (
            f"{name}: no bare grasp beside a wall at {wall_yaw:.2f} rad"
        )
        T = plan.T_object_hand
        open_digits = digit_points(list(hand.digits), flex_steps=2)[:, 0]  # (D, K, 3) in H
        pts = open_digits @ T[:3, :3].T + T[:3, 3]
        assert float((pts[..., :2] @ u).max()) <= wall - 0.012 + 1e-9  # 12 mm clear of the wall
        stiff = np.array([not d.leans_in for d in hand.digits])
        assert not ConvexBody.of(hull).within(pts[stiff].reshape(-1, 3), 0.012).any()
        x0, x1 = hand.palm_x_m
        corners = np.array(
            [[x, y, 0.0] for x in (x0, x1) for y in (-hand.palm_half_width_m, hand.palm_half_width_m)]
        )
        assert float(((corners @ T[:3, :3].T + T[:3, 3])[:, :2] @ u).max()) <= wall + 1e-9


def test_a_mounted_scoop_rests_on_its_stop_and_swings_only_inward() -> None:
    cell = load_softhand_cell(CELL)
    sim = build_softhand_sim_cell(cell, SCOOP)
    try:
        w = sim.world
        hinge = w.idx.hand.scoop_hinge
        assert hinge is not None
        w.advance(0.5)
        rest = float(w.bc.getJointState(w.robot, hinge)[0])
        assert cell.gripper.scoop_spring_rad < cell.gripper.scoop_stop_rad  # sprung beyond the stop
        assert rest == pytest.approx(cell.gripper.scoop_stop_rad, abs=0.01)  # so it rests on it
        # pushed outward at its edge by far more than its spring holds, it stays at the stop
        lo, hi = w.bc.getAABB(w.robot, w.idx.scoop_link)
        edge = ((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, lo[2] + 0.005)
        T = sim.arm.tcp_pose()
        out = T[:3, 0] * 5.0  # 5 N along H's x: out through the plate
        for _ in range(240):
            w.bc.applyExternalForce(w.robot, w.idx.scoop_link, out.tolist(), edge, pybullet.WORLD_FRAME)
            w.step()
        # a stiff stop: it gives a few degrees (Bullet's limits are stiff springs), where the
        # spring alone (0.3 N·m, with the push's 0.45 N·m) would let it swing out to its range's end
        assert float(w.bc.getJointState(w.robot, hinge)[0]) >= cell.gripper.scoop_stop_rad - 0.06
        for _ in range(240):  # pushed inward, it swings in
            w.bc.applyExternalForce(w.robot, w.idx.scoop_link, (-out).tolist(), edge, pybullet.WORLD_FRAME)
            w.step()
        assert float(w.bc.getJointState(w.robot, hinge)[0]) > rest + 0.1
    finally:
        sim.close()


def test_experiment_3_runs_from_the_trials_command_with_and_without_the_scoop(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    scoops = tmp_path / "scoops.json"
    row = {"scoop": "2B", "dx_mm": 72.0, "dy_mm": 5.0, "l_mm": 95.0, "w_mm": 43.0, "gamma_s_deg": 0.0}
    scoops.write_text(json.dumps({"scoops": [row]}))
    trials = tmp_path / "exp3.yaml"
    text = (ROOT / "config" / "trials" / "scoop_design_exp3.yaml").read_text()
    text = text.replace("../cells/", f"{ROOT}/config/cells/").replace(
        "../objects/", f"{ROOT}/config/objects/"
    )
    trials.write_text(text.replace("runs/design/scoops_softhand/scoops.json", str(scoops)))
    argv = ["trials", str(trials), "--object", "orange", "--trials-per-condition", "2", "--workers", "1"]
    assert main([*argv, "--out", str(tmp_path / "out"), "--json", "--quiet"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["scoop"]["trials"] == 2 and summary["bare"]["trials"] == 2
    assert summary["chosen"] == {"orange": ["2B"]}
    # the orange against the wall: lifted and carried by the hand with its scoop
    assert summary["scoop"]["success"] >= 1, summary["failed_in"]
    assert summary["errors"] == []
    results = json.loads((tmp_path / "out" / "results.json").read_text())
    assert {t["condition"] for t in results["trials"]} == {"scoop", "bare"}
    assert "79%" in (tmp_path / "out" / "results.md").read_text()


def test_experiment_3_without_designed_scoops_says_which_command_makes_them(tmp_path: Path) -> None:
    trials = tmp_path / "exp3.yaml"
    text = (ROOT / "config" / "trials" / "scoop_design_exp3.yaml").read_text()
    text = text.replace("../cells/", f"{ROOT}/config/cells/").replace(
        "../objects/", f"{ROOT}/config/objects/"
    )
    trials.write_text(text.replace("runs/design/scoops_softhand/scoops.json", str(tmp_path / "none.json")))
    assert main(["trials", str(trials), "--out", str(tmp_path / "out")]) == 2
