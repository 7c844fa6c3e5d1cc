"""Every physics judge behind a reported figure, on both sides, in the physics: a case it must
accept and a real case it must refuse. Replacing a judge by a constant (always yes, always no,
every force 0, no filter) fails one of these tests.

- tray pick judge ``hold_report``: test_judge.py (airborne in the scoops, beside, below) and
  here a meatball resting on the closed scoops (held, on the scoops) and a sausage pinched
  across the seam by the closing scoops (held, not on the scoops);
- damage monitor ``SqueezeMonitor``: a sustained squeeze versus a brief knock, and a clamp
  counted once (the clamping force), not once per scoop;
- place judge ``item_in_container``: inside the plate versus on the plate's rim and beside it;
- scoop-grasp ``SsgWorld.held_in_hand``: a carried bowl (test_scoop_grasp_behavior.py) versus
  an object that slid off onto the drop-off floor.
"""

from __future__ import annotations

from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given
from hypothesis import strategies as st
from scipy.spatial.transform import Rotation

from scoopcell.app.config.objects import load_object_set
from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.app.scoop_grasp.run import dropoff_pose
from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell
from scoopcell.sim_cell.tray.cell import SimCell
from scoopcell.sim_cell.tray.judge import SqueezeMonitor, hold_report, squeeze_force_n
from scoopcell.sim_cell.tray.scenes import item_in_container
from scoopcell.sim_cell.tray.world import SpawnedItem

ROOT = Path(__file__).resolve().parents[1]
SSG_CELL = ROOT / "config" / "cells" / "ssg_iiwa.yaml"


def _put(sim: SimCell, body: int, offset_tcp_m: tuple[float, float, float]) -> np.ndarray:
    """Put ``body`` at ``offset_tcp_m`` in the TCP frame (its z points out of the plates)."""
    T = sim.arm.tcp_pose()
    p = T[:3, :3] @ np.asarray(offset_tcp_m) + T[:3, 3]
    sim.world.bc.resetBasePositionAndOrientation(body, p.tolist(), [0.0, 0.0, 0.0, 1.0])
    return T


def _clamp_a_sausage(sim: SimCell, watch: Callable[[SpawnedItem], object] = lambda it: None) -> SpawnedItem:
    """A sausage standing across the seam of the open scoops (``watch`` sees it spawned):
    closing, their tips clamp it; half a second later."""
    sim.gripper.open(0.10)
    sausage = sim.world.spawn("sausage", (0.5, -0.15), 0.004, 0.0)
    watch(sausage)
    T = sim.arm.tcp_pose()
    p = T[:3, :3] @ np.array([0.0, 0.0, -0.035]) + T[:3, 3]
    upright = Rotation.from_euler("y", 90, degrees=True).as_quat().tolist()
    sim.world.bc.resetBasePositionAndOrientation(sausage.body, p.tolist(), upright)
    sim.gripper.close(1.0)
    sim.world.advance(0.5)
    return sausage


def test_a_sustained_squeeze_counts_and_a_brief_knock_does_not(sim: SimCell) -> None:
    """A meatball resting on the closed scoops loads them with its weight for as long as it
    lies there: the monitor's peak is that weight. A meatball thrown against a scoop wall
    knocks it once and flies off: its raw contact force is far above the monitor's peak."""
    world = sim.world
    resting = world.spawn("meatball", (0.5, 0.15), 0.004, 0.0)
    knocked = world.spawn("meatball", (0.5, -0.15), 0.004, 0.0)
    monitor = SqueezeMonitor(world, [resting, knocked])
    raw_peak_n = {resting.name: 0.0, knocked.name: 0.0}

    def raw() -> None:
        for it in (resting, knocked):
            f = sum(float(c[9]) for c in world.bc.getContactPoints(bodyA=it.body, bodyB=world.robot))
            raw_peak_n[it.name] = max(raw_peak_n[it.name], f)

    world.add_step_hook(raw, period_s=world.cell.sim.control_period_s)
    _put(sim, resting.body, (0.01, 0.0, -0.03))
    world.advance(1.0)
    weight_n = 0.015 * 9.81
    assert hold_report(world, resting).held
    assert 0.7 * weight_n <= monitor.peak_force_n[resting.name] <= 3.0 * weight_n

    # The knock: from 6 cm beside the scoops, thrown at them at 2 m/s across their width.
    T = _put(sim, knocked.body, (0.0, 0.06, -0.03))
    v = T[:3, :3] @ np.array([0.0, -2.0, 0.0])
    world.bc.resetBaseVelocity(knocked.body, v.tolist(), [0.0, 0.0, 0.0])
    world.advance(0.4)
    assert raw_peak_n[knocked.name] > 2.0 * weight_n, "the throw never hit the scoops"
    assert monitor.peak_force_n[knocked.name] < 0.5 * raw_peak_n[knocked.name]


def test_an_item_resting_on_the_scoops_is_on_them_and_one_clamped_between_them_is_pinched(
    sim: SimCell,
) -> None:
    world = sim.world
    resting = world.spawn("meatball", (0.5, 0.15), 0.004, 0.0)
    _put(sim, resting.body, (0.01, 0.0, -0.03))
    world.advance(0.5)
    r = hold_report(world, resting)
    assert r.held and r.on_scoops, r
    world.bc.removeBody(resting.body)
    world.items_in_world.remove(resting)
    sausage = _clamp_a_sausage(sim)
    r = hold_report(world, sausage)
    assert r.held and not r.on_scoops, r
    assert r.side_force_n > 2.0 * r.weight_n


def test_an_item_lying_on_a_plates_rim_or_beside_it_is_not_in_it(sim: SimCell) -> None:
    """The place judge: a meatball on the plate's floor is in the plate; one balanced on its
    rim, or on the table beside it, is not."""
    world = sim.world
    plate = world.cell.container("plate")
    x, y, z = plate.pose.xyz_m
    inside = world.spawn("meatball", (x, y), z + plate.floor_thickness_m, 0.0)
    rim_r = (plate.top_diameter_m or plate.inner_diameter_m or 0.0) / 2 + plate.wall_thickness_m / 2
    beside = world.spawn("meatball", (x, y + rim_r + 0.05), 0.0, 0.0)
    world.advance(0.5)
    assert item_in_container(world, inside, plate)
    assert not item_in_container(world, beside, plate)
    # On the rim: held there (the judge asks where it lies, not whether it could stay).
    rim = world.spawn("meatball", (x - 0.3, y), 0.0, 0.0)
    world.bc.resetBasePositionAndOrientation(
        rim.body, [x + rim_r, y, z + plate.wall_height_m + 0.015], [0.0, 0.0, 0.0, 1.0]
    )
    world.bc.performCollisionDetection()
    assert not item_in_container(world, rim, plate)


def test_an_object_that_slid_off_onto_the_dropoff_floor_is_not_held(tmp_path: Path) -> None:
    """``held_in_hand`` at the drop-off refuses an object lying on the drop-off's floor under
    the hand (it touches the box, not only the hand), and one on the table far from it."""
    cell = load_ssg_cell(SSG_CELL)
    sim = build_ssg_sim_cell(cell, seed=1, cache_dir=tmp_path / "models")
    try:
        box = cell.container(cell.dropoff)
        drop = box.pose.xyz_m
        sim.arm.move_to_pose(dropoff_pose(cell))
        tcp = sim.arm.tcp_pose()[:3, 3]
        placed = sim.world.place_object(load_object_set()["gelatin_box"], (0.58, 0.0), 0.0)
        sim.world.advance(0.3)
        assert not sim.world.held_in_hand(placed, tcp, drop[2])  # on the table, far away
        # Slid off the scoop: lying on the drop-off box's floor, right under the hand.
        floor_top = drop[2] + box.floor_thickness_m
        sim.world.bc.resetBasePositionAndOrientation(
            placed.body, [drop[0], drop[1], floor_top + 0.03], [0.0, 0.0, 0.0, 1.0]
        )
        sim.world.advance(0.5)
        assert sim.world.touching_world(placed)
        assert not sim.world.held_in_hand(placed, tcp, drop[2])
    finally:
        sim.close()


def test_a_clamped_sausage_is_squeezed_by_the_clamping_force_not_by_both_scoops_together(
    sim: SimCell,
) -> None:
    """Two scoops clamping with F from either side compress the sausage with F: the monitor
    reads about half of the two scoops' summed contact force (what the judge read before),
    and at least each scoop's own force."""
    world = sim.world
    monitors: list[SqueezeMonitor] = []
    sausage = _clamp_a_sausage(sim, lambda it: monitors.append(SqueezeMonitor(world, [it])))
    monitor = monitors[0]
    contacts = world.bc.getContactPoints(bodyA=sausage.body, bodyB=world.robot)
    by_scoop: dict[int, float] = {}
    for c in contacts:
        by_scoop[c[4]] = by_scoop.get(c[4], 0.0) + float(c[9])
    assert len(by_scoop) == 2, f"not clamped by both scoops: {by_scoop}"
    total_n = sum(by_scoop.values())
    squeeze_n = squeeze_force_n(np.array([np.asarray(c[7]) * c[9] for c in contacts]))
    assert max(by_scoop.values()) - 1e-6 <= squeeze_n <= 0.7 * total_n
    assert monitor.peak_force_n[sausage.name] >= 0.8 * squeeze_n


@given(
    st.lists(
        st.tuples(*[st.floats(-50, 50, allow_nan=False)] * 3).filter(lambda v: np.linalg.norm(v) > 1e-3),
        min_size=1,
        max_size=8,
    ),
    st.floats(0.01, 50.0),
)
def test_the_squeeze_lies_between_the_largest_force_and_their_sum(forces, pinch_n) -> None:  # type: ignore[no-untyped-def]
    f = np.array(forces)
    norms = np.linalg.norm(f, axis=1)
    s = squeeze_force_n(f)
    assert norms.max() - 1e-9 <= s <= norms.sum() + 1e-9
    assert squeeze_force_n(np.array([[pinch_n, 0, 0], [-pinch_n, 0, 0]])) == pytest.approx(pinch_n)
    assert squeeze_force_n(np.array([[0, 0, pinch_n]] * 2)) == pytest.approx(2 * pinch_n)
    assert squeeze_force_n(np.zeros((0, 3))) == 0.0
