"""``scoopcell render CELL --out FILE``: a picture of a simulated cell (or of its gripper),
built from the cell, task or bench file, with PyBullet's CPU renderer."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from scoopcell.app.cli.common import EXIT_BAD_INPUT, EXIT_OK, Subparsers, to_stderr
from scoopcell.app.config.kinds import find_config, read_kind


def register(sub: Subparsers) -> None:
    """Add ``render`` to the command line."""
    p = sub.add_parser("render", help="a picture of a simulated cell or of its gripper (PNG or JPEG)")
    p.add_argument("config", help="cell, task or SSG bench file (a task file's sources are filled)")
    p.add_argument("--out", required=True, help="picture file (.png or .jpg)")
    p.add_argument("--gripper", action="store_true", help="frame the gripper instead of the whole cell")
    p.add_argument("--yaw-deg", type=float, default=50.0, help="camera yaw about the world z axis")
    p.add_argument("--pitch-deg", type=float, default=-30.0, help="camera pitch (negative: from above)")
    p.add_argument("--size", default="1024x768", help="WIDTHxHEIGHT in pixels")
    p.add_argument("--seed", type=int, default=0, help="the scene's seed")
    p.add_argument(
        "--object", action="append", default=None, help="SSG bench: objects to put on the table (repeatable)"
    )
    p.add_argument("--objects", default=None, help="SSG bench: objects file (default: Table 3.3's)")
    p.set_defaults(func=render_command)


def _size(text: str) -> tuple[int, int]:
    w, sep, h = text.lower().partition("x")
    if not sep or not w.isdigit() or not h.isdigit() or not (16 <= int(w) <= 4096 and 16 <= int(h) <= 4096):
        raise ValueError(f"--size {text!r}: expected WIDTHxHEIGHT, 16 to 4096 pixels each, e.g. 1024x768")
    return int(w), int(h)


def render_command(args: argparse.Namespace) -> int:
    """Build the world of the file's kind, frame it and write the picture."""
    import cv2

    from scoopcell.sim_cell.render import gripper_view, render, scene_view

    try:
        width, height = _size(args.size)
    except ValueError as e:
        to_stderr(f"scoopcell render: {e}")
        return EXIT_BAD_INPUT
    out = Path(args.out)
    if out.suffix.lower() not in (".png", ".jpg", ".jpeg"):
        to_stderr(f"scoopcell render: --out {out}: a .png or .jpg file")
        return EXIT_BAD_INPUT
    path = find_config(Path(args.config))
    sim = _bench(path, args) if read_kind(path) == "scoop_grasp" else _tray_cell(path, args.seed)
    try:
        framing = gripper_view if args.gripper else scene_view
        rgb = render(sim.world, framing(sim.world, args.yaw_deg, args.pitch_deg), width, height)
    finally:
        sim.close()
    out.parent.mkdir(parents=True, exist_ok=True)
    if not cv2.imwrite(str(out), cv2.cvtColor(rgb, cv2.COLOR_RGB2BGR)):
        to_stderr(f"scoopcell render: could not write {out}")
        return EXIT_BAD_INPUT
    to_stderr(f"scoopcell render: {out} ({width}×{height})")
    return EXIT_OK


def _bench(path: Path, args: argparse.Namespace) -> Any:
    """The SSG bench with ``--object`` objects on its table, settled."""
    from scoopcell.app.config.objects import load_object_set, pick_objects
    from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
    from scoopcell.sim_cell.scoop_grasp.bench import build_ssg_sim_cell

    known = load_object_set(args.objects)
    names = pick_objects(known, args.object, "scoopcell render: --object") if args.object else []
    cell = load_ssg_cell(path)
    sim = build_ssg_sim_cell(cell, seed=args.seed)
    x0, y0 = cell.object_area_xy_m
    for k, name in enumerate(names):
        sim.world.place_object(known[name], (x0, y0 + 0.2 * (k - (len(names) - 1) / 2)), 0.0)
    sim.world.advance(0.5)
    return sim


def _tray_cell(path: Path, seed: int) -> Any:
    """The tray cell; a task file's sources filled and settled."""
    import numpy as np

    from scoopcell.app.tray.run import fill_sources
    from scoopcell.app.tray.sim_process import load_sim_config
    from scoopcell.sim_cell.tray.cell import build_sim_cell

    cell, items, task, _ = load_sim_config(path)
    sim = build_sim_cell(cell, items, seed=seed)
    if task is not None:
        fill_sources(sim.world, task.sources, cell, np.random.default_rng(seed))
        sim.world.advance(1.0)
    return sim
