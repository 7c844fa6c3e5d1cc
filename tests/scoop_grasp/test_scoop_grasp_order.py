"""A scoop-grasp order under the cell controller: the grasp's states nested in the cell
machine's ``running``, on the shared state runner, through zenoh device clients."""

from __future__ import annotations

from pathlib import Path

from scoopcell.app.config.objects import load_object_set
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.app.scoop_grasp.run import bench_grasp_settings
from scoopcell.behaviors.cell_machine import CellController
from scoopcell.behaviors.scoop_grasp.machine import SCOOP_GRASP_ORDER_MACHINE, outcomes_from
from scoopcell.behaviors.scoop_grasp.order import GraspLine, GraspOrderSettings, ScoopGraspOrder
from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell
from tests.scoop_grasp.test_scoop_grasp_behavior import CELL, served_bench


def test_the_order_machine_ends_every_grasp_in_next() -> None:
    states = SCOOP_GRASP_ORDER_MACHINE["states"]
    assert "done" not in states and "failed" not in states and states[-1] == "next"
    dests = {t["dest"] for t in SCOOP_GRASP_ORDER_MACHINE["transitions"]}
    assert "next" in dests and not dests & {"done", "failed"}
    assert outcomes_from("release") == ("succeeded", "failed", "timed_out")  # failures: retreat
    assert outcomes_from("next") == ("more", "finished")
    assert outcomes_from("retreat") == ("succeeded", "failed", "timed_out")


def test_an_order_of_two_lines_grasps_the_bowl_and_then_fails_cleanly_on_an_empty_table(
    tmp_path: Path,
) -> None:
    """The first line carries the bowl to the drop-off; the second finds nothing left on the
    table (the bowl is in the box): it fails in perceive and the order still ends ``done``."""
    cell = load_ssg_cell(CELL)
    sim = build_ssg_sim_cell(cell, seed=5, cache_dir=tmp_path / "models")
    placed = sim.world.place_object(load_object_set()["metal_bowl"], (0.58, 0.01), 0.4)
    sim.world.advance(0.5)
    with served_bench(sim, "o1") as clients:
        events: list[tuple[str, dict]] = []
        ctl = CellController(stop_arm=clients.arm.stop, task_machine=SCOOP_GRASP_ORDER_MACHINE)
        order = ScoopGraspOrder(
            clients.arm,
            clients.hand,
            clients.camera,
            cell.gripper.geometry(),
            [GraspLine("metal_bowl"), GraspLine("metal_bowl")],
            ctl,
            GraspOrderSettings(bench_grasp_settings(cell), tuple(cell.arm.home_q_rad), wait_in_fault=False),
            on_event=lambda name, data: events.append((name, data)),
        )
        results = order.run()
        assert ctl.state_name == "done"
        assert results[0].outcome == "done", results[0]
        assert results[1].outcome == "failed" and results[1].failed_in == "perceive"
        drop = cell.container(cell.dropoff)
        c = sim.world.object_centre(placed)
        assert abs(c[0] - drop.pose.xyz_m[0]) < 0.2 and abs(c[1] - drop.pose.xyz_m[1]) < 0.2
        assert [d["line"] for n, d in events if n == "grasp_line_finished"] == [0, 1]
