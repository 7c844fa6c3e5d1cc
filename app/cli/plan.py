"""``scoopcell plan scoop-grasp --object NAME``: the GA's pre-grasp plan (thesis Eq. 3.2)
within the bounds the bench's grasp plans in (``BenchBounds``): the pose printed is the one
``scoopcell grasp`` would take for the object in the plane's frame."""

from __future__ import annotations

import argparse
import json
import math
from dataclasses import asdict

from scoopcell.app.cli.common import EXIT_BAD_INPUT, EXIT_OK, Subparsers, to_stderr


def register(sub: Subparsers) -> None:
    """Add ``plan`` to the command line."""
    plan = sub.add_parser("plan", help="run a planner and print its plan")
    plan.add_argument("what", choices=["scoop-grasp"])
    plan.add_argument("--object", required=True, help="an object of the objects file, e.g. apple")
    plan.add_argument(
        "--objects",
        default=None,
        help="objects file (default config/objects/table_3_3.yaml, thesis Table 3.3)",
    )
    plan.add_argument(
        "--plane", choices=["table", "wall"], default="table", help="the plane the scoop slides on"
    )
    plan.add_argument(
        "--at-wall", action="store_true", help="on the table, toward a wall the object leans on"
    )
    plan.add_argument("--objective", choices=["f_o1", "f_o2"], default="f_o2")
    plan.add_argument("--seed", type=int, default=0)
    plan.add_argument("--json", action="store_true")
    plan.set_defaults(func=plan_command)


def plan_command(args: argparse.Namespace) -> int:
    """Plan and print x*, the fitness and the GA's effort."""
    from scoopcell.app.config.loading import ConfigError
    from scoopcell.app.config.objects import load_object_set, pick_objects
    from scoopcell.planners.scoop_grasp.plan import plan_on_bench

    try:
        objects = load_object_set(args.objects)
        pick_objects(objects, [args.object], "scoopcell plan: --object")
    except ConfigError as e:
        to_stderr(str(e))
        return EXIT_BAD_INPUT
    plan = plan_on_bench(objects[args.object], args.objective, args.plane, args.at_wall, args.seed)
    if args.json:
        print(json.dumps(asdict(plan)))
        return EXIT_OK
    x = plan.x
    print(
        f"{plan.object} on the {plan.plane} ({plan.objective}): θR {math.degrees(x['theta_r_rad']):.1f}°, "
        f"θL {math.degrees(x['theta_l_rad']):.1f}°, d {1e3 * x['d_m']:.1f} mm, "
        f"γ {math.degrees(x['gamma_rad']):.1f}°, α {math.degrees(x['alpha_rad']):.1f}°"
    )
    print(
        f"  fitness {plan.fitness:.3f} (GII {plan.gii:.3f}, A_scoop/A_tot {plan.area_ratio:.3f}); "
        f"{plan.generations} generations, {plan.evaluations} evaluations in {plan.time_s:.2f} s"
    )
    return EXIT_OK
