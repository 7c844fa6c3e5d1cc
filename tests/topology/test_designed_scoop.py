"""A designed scoop plate in the simulation: holes where the design removed material, tiles as
stiff as its finite elements say, and the stiffness model behaving as a plate does."""

from __future__ import annotations

import numpy as np
import pybullet

from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
from scoopcell.planners.topology.scoop_plate import ScoopPlate, plate_design
from tests.conftest import ROOT

PLATE = ScoopPlate(element_size_m=0.0035, thickness_m=0.0035)


def _holed_density() -> np.ndarray:
    nx, ny, _ = PLATE.shape_el
    density = np.ones((ny, nx))
    density[8:16, 6:14] = 0.0  # a 28 × 28 mm window mid-plate
    return density.ravel()


def test_tiles_of_a_cantilever_plate_soften_toward_the_tip_and_where_material_is_removed() -> None:
    """Held at the hinge, a solid plate is stiffest next to it; a window cut between the hinge
    and the tip makes every tile beyond it softer (the load's path to the hinge is weaker)."""
    solid = np.array(
        plate_design(PLATE, np.ones(PLATE.design_grid.n_elements), "original").tile_stiffness_n_m
    )
    holed = np.array(plate_design(PLATE, _holed_density(), "holed").tile_stiffness_n_m)
    assert (np.diff(solid, axis=0) < 0).all()  # rows from the hinge to the tip
    assert (holed[2:] < 0.9 * solid[2:]).all()


def test_a_designed_scoop_has_its_holes_and_tile_stiffness_in_the_simulation() -> None:
    """Mounted on the SSG in PyBullet: a ray down through the window meets nothing of the scoop,
    one through kept material meets a tile, and each tile's contact stiffness is its design's."""
    from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell

    cell = load_ssg_cell(ROOT / "config/cells/ssg_ur5.yaml")
    design = plate_design(PLATE, _holed_density(), "holed")
    gripper = cell.gripper.model_copy(
        update={"scoop_design": design, "scoop_width_m": PLATE.width_m, "scoop_length_m": PLATE.length_m}
    )
    sim = build_ssg_sim_cell(cell.model_copy(update={"gripper": gripper}), seed=0)
    try:
        w = sim.world
        state = w.bc.getLinkState(w.robot, w.idx.scoop_link, computeForwardKinematics=True)
        R = np.array(pybullet.getMatrixFromQuaternion(state[5])).reshape(3, 3)
        origin = np.array(state[4])

        def ray_hits(x_s: float, y_s: float) -> int:
            top = origin + R @ np.array([y_s, x_s - PLATE.width_m / 2, 0.02])
            bottom = origin + R @ np.array([y_s, x_s - PLATE.width_m / 2, -0.02])
            hit = w.bc.rayTest(top.tolist(), bottom.tolist())[0]
            return -1 if hit[0] != w.robot else int(hit[1])

        h = PLATE.element_size_m
        assert ray_hits(10 * h, 12 * h) == -1  # the window
        assert ray_hits(3 * h, 12 * h) in w.idx.scoop_tile_links  # kept material beside it
        names = {w.bc.getJointInfo(w.robot, j)[12].decode(): j for j in range(w.bc.getNumJoints(w.robot))}
        tile = names["ssg_scoop_tile_0_0"]
        stiffness = w.bc.getDynamicsInfo(w.robot, tile)[9]
        assert abs(stiffness - design.tile_stiffness_n_m[0][0]) < 1e-3 * design.tile_stiffness_n_m[0][0]
    finally:
        sim.close()
