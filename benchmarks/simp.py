"""Benchmark of SIMP (thesis ch. 7.2.3) against a peer on the classic MBB beam (60 × 20
elements, volume fraction 0.5, penalty 3, filter radius 1.5, ≤ 150 iterations, tolerance 1e-3),
then the scoop plate at its default mesh; prints one JSON object.

- mbb_compliance, simp_s: our final compliance and wall time.
- peer_compliance, peer_s: pyMOTO's (density filter, OC) on the same problem.
- mbb_compliance_rel_diff: |ours − peer| / peer (target ≤ 0.01).
- plate_s, plate_iterations, plate_dofs: one optimisation of the 70 × 101 × 4 mm scoop plate
  (2 mm cubes) under a load case of two loads and two fixed regions.

Usage: .venv/bin/python benchmarks/simp.py [--no-plate]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
import warnings
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from scoopcell.planners.topology.scoop_plate import (  # noqa: E402
    PlateLoadCase,
    PlateRegion,
    ScoopPlate,
    scoop_plate_problem,
)
from scoopcell.planners.topology.simp import SimpSettings, mbb_beam, optimise_compliance  # noqa: E402
from tests.peers.pymoto_mbb import pymoto_mbb_compliance  # noqa: E402


def main() -> None:
    """Run both codes on the MBB beam (and ours on the plate), print the figures."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--no-plate", action="store_true", help="skip the scoop plate (about a minute)")
    args = parser.parse_args()
    t0 = time.perf_counter()
    ours = optimise_compliance(mbb_beam(60, 20), SimpSettings())
    simp_s = time.perf_counter() - t0
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        peer, _ = pymoto_mbb_compliance()
    peer_s = time.perf_counter() - t0
    figures: dict[str, float | int | bool] = {
        "mbb_compliance": round(ours.compliance_j, 4),
        "peer_compliance": round(peer, 4),
        "mbb_compliance_rel_diff": round(abs(ours.compliance_j - peer) / peer, 5),
        "simp_s": round(simp_s, 2),
        "peer_s": round(peer_s, 2),
        "mbb_iterations": ours.iterations,
    }
    if not args.no_plate:
        plate = ScoopPlate()
        load_case = PlateLoadCase(
            loads=(
                (PlateRegion(0.025, 0.045, 0.055, 0.075), 2.0),
                (PlateRegion(0.025, 0.045, 0.005, 0.02), 2.0),
            ),
            fixed=(PlateRegion(0.0, 0.01, 0.005, 0.02), PlateRegion(0.06, 0.07, 0.005, 0.02)),
        )
        problem = scoop_plate_problem(plate, load_case)
        t0 = time.perf_counter()
        result = optimise_compliance(problem, SimpSettings())
        figures |= {
            "plate_s": round(time.perf_counter() - t0, 1),
            "plate_iterations": result.iterations,
            "plate_converged": result.converged,
            "plate_dofs": problem.grid.n_dofs,
        }
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
