"""The scoop grasp end to end on the simulated SSG bench, through zenoh device clients:
perception on the rendered RGB-D cloud, the GA plan, the force-controlled slide, the caging
and the carry, judged by the physics (no constraint ever joins object and hand). And the
trials runner of Experiments 1 and 2 on a shortened protocol."""

from __future__ import annotations

import contextlib
import json
import math
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from scoopcell.app.config.objects import load_object_set
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.app.scoop_grasp.run import against_wall_xy, bench_grasp_settings, dropoff_pose, grasp_in_sim
from scoopcell.app.scoop_grasp.sim_service import SsgBenchClients, connect_ssg_bench, serve_ssg_bench
from scoopcell.app.scoop_grasp.trials import (
    load_ssg_trials,
    plan_ssg_trials,
    run_ssg_trial,
    summarise_ssg,
    write_ssg_outputs,
)
from scoopcell.behaviors.scoop_grasp.executor import ScoopGraspSettings
from scoopcell.behaviors.scoop_grasp.machine import SCOOP_GRASP_MACHINE
from scoopcell.behaviors.scoop_grasp.order import run_single_grasp
from scoopcell.devices.errors import DeviceError
from scoopcell.sim_cell.scoop_grasp.bench import SsgSimCell, build_ssg_sim_cell
from tests.peers.zenoh_helpers import connecting_session, free_port, listening_session

ROOT = Path(__file__).resolve().parents[2]
CELL = ROOT / "config" / "cells" / "ssg_iiwa.yaml"


@contextlib.contextmanager
def served_bench(sim: SsgSimCell, cell_id: str) -> Iterator[SsgBenchClients]:
    """The bench's nodes on one loopback session, its clients on another."""
    port = free_port()
    srv, cli = listening_session(port), connecting_session(port)
    served = serve_ssg_bench(srv, cell_id, sim)
    clients = connect_ssg_bench(cli, cell_id)
    try:
        yield clients
    finally:
        clients.disconnect()
        served.close()
        cli.close()
        srv.close()
        sim.close()


def test_a_metal_bowl_is_scooped_off_the_table_and_carried_through_zenoh(tmp_path: Path) -> None:
    cell = load_ssg_cell(CELL)
    sim = build_ssg_sim_cell(cell, seed=5, cache_dir=tmp_path / "models")
    placed = sim.world.place_object(load_object_set()["metal_bowl"], (0.58, 0.01), 0.4)
    sim.world.advance(0.5)
    with served_bench(sim, "t1") as clients:
        drop = cell.container(cell.dropoff).pose.xyz_m
        T_drop = dropoff_pose(cell)

        def held() -> bool:  # the physics' view, asked at the drop-off
            return sim.world.held_in_hand(placed, sim.arm.tcp_pose()[:3, 3], drop[2])

        events: list[str] = []
        report = run_single_grasp(
            clients.arm,
            clients.hand,
            clients.camera,
            cell.gripper.geometry(),
            ScoopGraspSettings(arm_base_xy_m=(-0.2, 0.0), dropoff_pose=T_drop),
            tuple(cell.arm.home_q_rad),
            on_event=lambda name, data: events.append(f"{name}:{data.get('state', '')}"),
            held=held,
            object_name="metal_bowl",
        )
        assert report.outcome == "done", report
        assert report.held_at_dropoff is True
        assert [s for s, _ in report.trace] == [t["source"] for t in SCOOP_GRASP_MACHINE["transitions"][:11]]
        assert report.plane == "table" and report.plan is not None and report.plan.fitness > 0
        assert sim.world.bc.getNumConstraints() == 0  # nothing welded the bowl to the hand
        # Released over the drop-off box: the bowl is down in it (a 16 cm bowl may lean on a wall).
        sim.world.advance(1.5)
        c = sim.world.object_centre(placed)
        assert abs(c[0] - drop[0]) < 0.15 and abs(c[1] - drop[1]) < 0.15 and c[2] < 0.11
        assert any(sim.world.bc.getContactPoints(placed.body, b) for b in sim.world.containers.values())
        assert "scene:" in events and "plan:" in events


def test_the_hand_and_depth_camera_nodes_refuse_bad_calls_and_send_exact_depth(tmp_path: Path) -> None:
    sim = build_ssg_sim_cell(load_ssg_cell(CELL), seed=2, cache_dir=tmp_path / "models")
    with served_bench(sim, "t2") as clients:
        with pytest.raises(DeviceError, match="theta_r_rad"):
            clients.hand.call("set_dovetails", {"theta_r_rad": 9.0, "theta_l_rad": 0.0}, motion=True)
        with pytest.raises(DeviceError, match="outside"):
            clients.hand.set_dovetails(3.0, 0.0)  # within the schema, beyond the joint
        with pytest.raises(DeviceError, match="effort"):
            clients.hand.call("flex_fingers", {"effort": -1}, motion=True)
        s = clients.hand.set_dovetails(0.5, -0.5)
        assert s.dovetail_rad == pytest.approx((0.5, -0.5), abs=0.02)
        remote = clients.camera.read_rgbd()
        local = sim.camera.read_rgbd()
        assert remote.depth_m.shape == local.depth_m.shape
        ok = local.depth_m > 0
        diff = np.abs(remote.depth_m[ok] - local.depth_m[ok])  # two draws of 1 mm noise, mm steps
        assert float(np.median(diff)) < 0.0015 and float(np.mean(diff)) < 0.002
        assert np.allclose(remote.T_world_camera, local.T_world_camera)


def test_experiment_2_trials_report_wall_and_table_in_table_3_4_layout(tmp_path: Path) -> None:
    src = (ROOT / "config" / "trials" / "ssg_exp2_any_yaw.yaml").read_text()
    objects_file = ROOT / "config" / "objects" / "table_3_3.yaml"
    src = src.replace("../cells/ssg_iiwa.yaml", str(CELL)).replace(
        "../objects/table_3_3.yaml", str(objects_file)
    )
    src = src.replace("trials_per_condition: 9", "trials_per_condition: 1")
    src = (
        src.split("objects:")[0]
        + "objects: [metal_bowl, gelatin_box]\n"
        + src.split("          screwdriver, chips_can, plastic_funnel]\n")[1]
    )
    path = tmp_path / "exp2.yaml"
    path.write_text(src)
    cfg = load_ssg_trials(path)
    specs = plan_ssg_trials(cfg, path)
    assert [(s.object, s.condition) for s in specs] == [
        ("metal_bowl", "wall"),
        ("gelatin_box", "wall"),
        ("metal_bowl", "table"),
        ("gelatin_box", "table"),
    ]
    # Against the wall: the object's hull, turned by the trial's yaw, ends 1 mm from the wall.
    cell = load_ssg_cell(CELL)
    for s in specs:
        obj = load_object_set()[s.object]
        x, _ = against_wall_xy(cell, obj, s.xy_m, s.yaw_rad)
        hull = obj.mesh.convex_hull
        verts = (hull.vertices - obj.com_m) @ Rotation.from_euler("z", s.yaw_rad).as_matrix().T
        assert x + verts[:, 0].max() == pytest.approx(cell.wall_face_x_m() - 0.001, abs=1e-9)
    results = [run_ssg_trial(s) for s in specs]
    assert all(r.error is None for r in results), [r.error for r in results]
    # The bowl stands out of the wall past the straight fingers; its perceived hull is solid,
    # but the camera saw into it: the executor hands the planner that, and a pose is found.
    assert results[0].failed_in != "plan", results[0].reason
    summary = summarise_ssg(results, cfg)
    for key in ("wall", "table", "total"):
        assert summary[key]["trials"] == (4 if key == "total" else 2)
    assert summary["total"]["success"] == sum(r.success for r in results)
    assert set(summary["per_object"]) == {"metal_bowl", "gelatin_box"}
    assert sum(summary["failure_classes"].values()) == 4 - summary["total"]["success"]
    write_ssg_outputs(tmp_path / "out", summary, results, cfg)
    md = (tmp_path / "out" / "results.md").read_text()
    assert "Exp. 2 (wall) ours | thesis" in md and "56/99" in md and "85/99" in md
    plot = tmp_path / "out" / "ours_vs_thesis.png"
    assert plot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and plot.stat().st_size > 5000


def test_a_bad_trials_file_names_the_field(tmp_path: Path) -> None:
    from scoopcell.app.config.loading import ConfigError

    bad = tmp_path / "bad.yaml"
    bad.write_text(f"kind: scoop_grasp\nexperiment: 1\ncell: {CELL}\nobjects: [teapot]\nconditions: []\n")
    with pytest.raises(ConfigError, match="teapot"):
        load_ssg_trials(bad)
    bad.write_text(f"kind: scoop_grasp\nexperiment: 3\ncell: {CELL}\nobjects: [apple]\nconditions: []\n")
    with pytest.raises(ConfigError, match="experiment"):
        load_ssg_trials(bad)


def test_chips_cans_ride_the_open_scoop_and_a_screwdriver_is_taken_across_its_length() -> None:
    """Exp. 1's first three chips-can trials and two screwdrivers lying along the slide: the
    250 mm can stands on the open scoop (closing it toppled the can: 1/10 before), at least two
    of three reach the drop-off; the screwdrivers are planned across their length (γ* beyond
    60°: nothing within ±60° is feasible) and at least one is carried."""
    path = ROOT / "config" / "trials" / "ssg_exp1.yaml"
    specs = plan_ssg_trials(load_ssg_trials(path), path)
    chips = [run_ssg_trial(s) for s in [s for s in specs if s.object == "chips_can"][:3]]
    assert all(r.error is None for r in chips)
    assert sum(r.success for r in chips) >= 2, [(r.failed_in, r.contacts) for r in chips]
    along = [s for s in specs if s.object == "screwdriver" and abs(math.cos(s.yaw_rad)) > 0.87][:2]
    drivers = [run_ssg_trial(s) for s in along]
    for r in drivers:
        assert r.error is None and r.failed_in != "plan" and r.x is not None, r.reason
        assert abs(json.loads(r.x)["gamma_rad"]) > math.radians(60)
    assert any(r.success for r in drivers), [(r.failed_in, r.contacts) for r in drivers]


def test_experiment_1_runs_on_an_objects_file_of_meshes() -> None:
    """``--objects`` and ``--object``: the Exp. 1 protocol on two of our own mesh objects (a
    hollow cup, an L bracket: non-convex, colliding as their convex pieces), judged by the
    same physics; most of them reach the drop-off."""
    path = ROOT / "config" / "trials" / "ssg_exp1.yaml"
    cfg = load_ssg_trials(
        path, objects_file=str(ROOT / "config" / "objects" / "own_meshes.yaml"), pick=["cup", "l_bracket"]
    )
    assert cfg.objects == ["cup", "l_bracket"]
    specs = plan_ssg_trials(cfg, path, per_condition=3)
    assert [s.object for s in specs] == ["cup"] * 3 + ["l_bracket"] * 3
    results = [run_ssg_trial(s) for s in specs]
    assert all(r.error is None for r in results), [r.error for r in results]
    assert sum(r.success for r in results) >= 4, [(r.object, r.failed_in, r.contacts) for r in results]


def _wall_grasp_peaks(
    spec_index: int, force_moves: list[str] | None = None, **overrides: float | None
) -> tuple[float, float, str | None]:
    """Rerun Exp. 2 trial ``spec_index`` on its seeded bench (with grasp ``overrides``) and
    return the largest push of the object on the table and wall together (N), the TCP's
    fastest speed over one physics step (m/s) and the state the grasp failed in; the arm's
    force moves' end statuses go to ``force_moves``."""
    path = ROOT / "config" / "trials" / "ssg_exp2_any_yaw.yaml"
    spec = plan_ssg_trials(load_ssg_trials(path), path)[spec_index]
    cell = load_ssg_cell(CELL)
    sim = build_ssg_sim_cell(cell, seed=spec.seed)
    try:
        obj = load_object_set()[spec.object]
        placed = sim.world.place_object(
            obj, against_wall_xy(cell, obj, spec.xy_m, spec.yaw_rad), spec.yaw_rad, spec.object_friction
        )
        sim.world.advance(0.5)
        w = sim.world
        walls = [w.table, *w.furniture.values()]
        peak_n, peak_m_s = [0.0], [0.0]
        last: list[tuple[float, np.ndarray]] = []

        def watch() -> None:
            f = sum(c[9] for b in walls for c in w.bc.getContactPoints(placed.body, b))
            peak_n[0] = max(peak_n[0], f)
            p = sim.arm.tcp_pose()[:3, 3]
            if last and w.time_s > last[0][0]:
                peak_m_s[0] = max(
                    peak_m_s[0], float(np.linalg.norm(p - last[0][1])) / (w.time_s - last[0][0])
                )
            last[:] = [(w.time_s, p)]

        w.add_step_hook(watch)
        force_move = sim.arm.force_move_linear

        def noted(*args: Any, **kwargs: Any) -> Any:
            r = force_move(*args, **kwargs)
            if force_moves is not None:
                force_moves.append(r.status)
            return r

        sim.arm.force_move_linear = noted  # type: ignore[method-assign]
        settings = bench_grasp_settings(
            cell, plane=spec.plane, objective=spec.objective, seed=spec.seed % 10_000, **overrides
        )
        rep = grasp_in_sim(sim, cell, settings, spec.object)
        return peak_n[0], peak_m_s[0], rep.failed_in
    finally:
        sim.close()


def test_a_slide_that_lands_the_fingers_on_the_object_stops_instead_of_crushing_it() -> None:
    """Exp. 2, down the wall, the gelatin box (trial 66): the plan leaves the straight fingers
    clear of it, but the wedge entering between box and wall pushes the box out under them
    and they land on its top. Without a stop on the force against the travel the stiff arm
    drove on and pressed the box into the table at over 200 N (the metal bowl's rim, before
    the plan kept the fingers clear of it, at 440 N); the slide now ends where the
    resistance rises 50 N above its start."""
    crushed_n, _, _ = _wall_grasp_peaks(66, slide_stop_n=None, tuck_stop_n=None)
    assert crushed_n > 150.0  # what pressing on does
    stopped_n, _, failed_in = _wall_grasp_peaks(66)
    assert stopped_n < 100.0, (stopped_n, crushed_n)
    assert failed_in not in ("slide", "flex", "cage")  # a stop on force is the slide's end, not a failure


def test_a_force_move_that_drives_a_joint_into_its_limit_stops_instead_of_slamming_the_arm() -> None:
    """A force move whose line turns the wrist 1.2 rad past where its last joint can go (Exp. 2
    trial 151's tuck did so before the wall's completion changed its plan): the IK answers on
    another branch, which once slammed the arm across in one control period (the TCP at
    13 m/s, a mug crushed into the wall at 660 N). The move now ends there, ``blocked`` (short
    of its goal), not ``stopped`` (an estop's status, which the engine takes for a
    preemption); a quarter turn less, the other joints take it up and it ends ``done``."""
    cell = load_ssg_cell(CELL)
    sim = build_ssg_sim_cell(cell, seed=0)
    try:
        w, arm = sim.world, sim.arm
        q_home = arm.joint_state().q_rad.copy()
        fastest, last = [0.0], [(w.time_s, arm.tcp_pose()[:3, 3])]

        def watch() -> None:
            p, (t0, p0) = arm.tcp_pose()[:3, 3], last[0]
            if w.time_s > t0:
                fastest[0] = max(fastest[0], float(np.linalg.norm(p - p0)) / (w.time_s - t0))
            last[0] = (w.time_s, p)

        w.add_step_hook(watch)
        ends = {}
        for turn_rad in (-0.9, -1.2):
            q = q_home.copy()
            q[6] += turn_rad
            ends[turn_rad] = arm.force_move_linear(arm.kin.fk(q), np.array([0.0, 0.0, 1.0]), 1.0, 0.05)
            arm.move_joints(q_home)
        assert ends[-0.9].status == "done"
        assert ends[-1.2].status == "blocked"
        assert abs(ends[-1.2].q_rad[6] - arm.kin.lower_rad[6]) < 0.05  # at the limit, not past it
        assert fastest[0] < 1.0, fastest[0]  # no slam
    finally:
        sim.close()
