"""``scoopcell design``: the parser of its sub-commands — ``topology`` (thesis ch. 7: force
campaign, analysis, SIMP, STL), ``scoops``, ``train-select`` and ``select`` (ch. 6). Their bodies
are in ``app/cli/design_commands.py``, imported only when one of them runs, so that every other
``scoopcell`` command starts without the topology stages or torch."""

from __future__ import annotations

import argparse

from scoopcell.app.cli.common import Subparsers
from scoopcell.app.scoop_design import HANDS
from scoopcell.planners.learning.train_settings import TrainSettings


def register(sub: Subparsers) -> None:
    """Add ``design`` to the command line."""
    de = sub.add_parser(
        "design", help="design gripper parts: scoops for a hand (ch. 6), the scoop's topology (ch. 7)"
    )
    what = de.add_subparsers(dest="design_what", required=True)
    topo = what.add_parser("topology", help="force campaign -> analysis -> SIMP -> STL of the scoop")
    topo.add_argument("config", help="topology design file, e.g. config/design/topology_ssg.yaml")
    topo.add_argument("--out", default=None, help="output folder (default runs/design/<config name>)")
    topo.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    topo.add_argument("--ray", default=None, metavar="ADDRESS", help="run the campaign on a Ray cluster")
    topo.add_argument("--json", action="store_true", help="print the summary as one JSON object")
    topo.add_argument("--quiet", action="store_true", help="no progress lines")
    topo.set_defaults(func=design_topology_command)
    sc = what.add_parser("scoops", help="optimal scoops over object-wall pairs, clustered (thesis ch. 6)")
    sc.add_argument("--hand", choices=HANDS, required=True, help="the hand the scoops are for")
    sc.add_argument(
        "--objects", default="config/objects/ycb_like.yaml", help="objects file (default: %(default)s)"
    )
    sc.add_argument("--object", action="append", default=None, help="only this object (repeatable)")
    sc.add_argument("--walls", type=int, default=6, help="random wall yaws per object (default: %(default)s)")
    sc.add_argument("--seed", type=int, default=6001, help="walls and GA seeds (default: %(default)s)")
    sc.add_argument("--out", default=None, help="output folder (default runs/design/scoops_<hand>)")
    sc.add_argument("--workers", type=int, default=None, help="worker processes (default: all cores)")
    sc.add_argument("--ray", default=None, metavar="ADDRESS", help="run the pairs on a Ray cluster")
    sc.add_argument("--json", action="store_true", help="print the scoops and timings as one JSON object")
    sc.add_argument("--quiet", action="store_true", help="no progress lines")
    sc.set_defaults(func=design_scoops_command)
    tr = what.add_parser("train-select", help="train the scoop-selection CNN on a labelling campaign (ch. 6)")
    # the SSG only: no SoftHand grasps were labelled (Experiment 3 mounts the scoop its grasp
    # model scores best)
    tr.add_argument("--hand", choices=("ssg",), default="ssg", help="the hand (default: %(default)s)")
    tr.add_argument(
        "--labels",
        default="runs/trials/scoop_design_labels",
        help="a 'selection: every' scoop-design campaign's folder (default: %(default)s)",
    )
    tr.add_argument("--out", default=None, help="checkpoint folder (default runs/design/select_<hand>)")
    tr.add_argument("--epochs", type=int, default=TrainSettings.epochs, help="(default: %(default)s)")
    tr.add_argument("--seed", type=int, default=0, help="(default: %(default)s)")
    tr.add_argument("--json", action="store_true", help="print the training summary as one JSON object")
    tr.set_defaults(func=train_select_command)
    se = what.add_parser("select", help="the CNN's predicted success of each scoop for an object at a wall")
    se.add_argument("--hand", choices=("ssg",), default="ssg", help="the hand (default: %(default)s)")
    se.add_argument("--object", required=True, help="an object of the objects file")
    se.add_argument(
        "--objects",
        default="config/objects/scoop_design_test.yaml",
        help="objects file (default: %(default)s)",
    )
    se.add_argument("--cell", default="config/cells/ssg_iiwa.yaml", help="bench file (default: %(default)s)")
    se.add_argument(
        "--yaw", type=float, default=0.0, help="the object's yaw at the wall, rad (default: %(default)s)"
    )
    se.add_argument("--model", default=None, help="checkpoint folder (default runs/design/select_<hand>)")
    se.add_argument("--seed", type=int, default=0, help="(default: %(default)s)")
    se.add_argument("--json", action="store_true", help="print the predictions as one JSON object")
    se.set_defaults(func=select_command)


def design_scoops_command(args: argparse.Namespace) -> int:
    """``design scoops`` (see ``design_commands``)."""
    from scoopcell.app.cli.design_commands import design_scoops_command as run

    return run(args)


def train_select_command(args: argparse.Namespace) -> int:
    """``design train-select`` (see ``design_commands``)."""
    from scoopcell.app.cli.design_commands import train_select_command as run

    return run(args)


def select_command(args: argparse.Namespace) -> int:
    """``design select`` (see ``design_commands``)."""
    from scoopcell.app.cli.design_commands import select_command as run

    return run(args)


def design_topology_command(args: argparse.Namespace) -> int:
    """``design topology`` (see ``design_commands``)."""
    from scoopcell.app.cli.design_commands import design_topology_command as run

    return run(args)
