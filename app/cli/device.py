"""``scoopcell device NAME --config CELL``: one real driver of a tray cell or an SSG bench
(the file's ``kind:``) as a zenoh node."""

from __future__ import annotations

import argparse
from pathlib import Path

from scoopcell.app.cli.common import EXIT_BAD_INPUT, ZENOH_CONFIG_HELP, Subparsers, to_stderr
from scoopcell.app.config.kinds import find_config, read_kind


def register(sub: Subparsers) -> None:
    """Add ``device`` to the command line."""
    dev = sub.add_parser("device", help="run one real device driver as a zenoh node")
    dev.add_argument(
        "kind",
        choices=["arm", "gripper", "hand", "camera", "ft"],
        help="the device's name in the cell file's devices: section (hand: the SSG bench's)",
    )
    dev.add_argument("--config", required=True, help="cell or SSG bench YAML file with a devices: section")
    dev.add_argument("--backend", default=None, help="must match the cell file's devices.<kind>.backend")
    dev.add_argument("--port", default=None, help="serial port (gripper)")
    dev.add_argument("--host", default=None, help="robot / sensor address (arm, ft)")
    dev.add_argument("--url", default=None, help="stream address (ESP32 camera)")
    dev.add_argument("--serial", default=None, help="RealSense serial number (depth camera)")
    dev.add_argument(
        "--playback", default=None, help="RealSense: play this recording (.db3/.bag) instead of a camera"
    )
    dev.add_argument("--cell-id", default=None)
    dev.add_argument("--zenoh-config", default=None, metavar="FILE", help=ZENOH_CONFIG_HELP)
    dev.add_argument(
        "--listen", action="append", default=None, help="zenoh endpoint to listen on (repeatable)"
    )
    dev.add_argument(
        "--connect",
        action="append",
        default=None,
        help="zenoh endpoint to connect to: the controller's (repeatable)",
    )
    dev.set_defaults(func=device_command)


def device_command(args: argparse.Namespace) -> int:
    """Connect the configured driver and serve it until signalled."""
    from scoopcell.app.config.loading import load_cell
    from scoopcell.app.scoop_grasp.bench_file import load_ssg_cell
    from scoopcell.app.services.device_process import DriverCell, NoSuchBackend, run_device_process

    path = find_config(Path(args.config))
    loaded = load_ssg_cell(path) if read_kind(path) == "scoop_grasp" else load_cell(path)
    cell: DriverCell = loaded.model_copy(update={"cell_id": args.cell_id}) if args.cell_id else loaded
    overrides = {
        "backend": args.backend,
        "port": args.port,
        "host": args.host,
        "url": args.url,
        "serial": args.serial,
        "playback_file": args.playback,
    }
    overrides = {k: v for k, v in overrides.items() if v is not None}
    try:
        return run_device_process(
            cell,
            args.kind,
            overrides,
            args.listen,
            say=to_stderr,
            zenoh_config=args.zenoh_config,
            connect=args.connect,
        )
    except NoSuchBackend as e:
        to_stderr(f"scoopcell device: {e}")
        return EXIT_BAD_INPUT
