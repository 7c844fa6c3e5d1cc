"""``scoopcell panel``: the operator panel in the browser, a zenoh client of a cell service."""

from __future__ import annotations

import argparse

from scoopcell.app.cli.common import EXIT_BAD_INPUT, EXIT_OK, ZENOH_CONFIG_HELP, Subparsers, to_stderr


def register(sub: Subparsers) -> None:
    """Add ``panel`` to the command line."""
    p = sub.add_parser(
        "panel",
        help="serve the operator panel: the cell live in a browser, and its commands (a zenoh client like ctl)",
    )
    p.add_argument(
        "--connect", action="append", required=True, help="zenoh endpoint of the cell service (repeatable)"
    )
    p.add_argument("--cell-id", default="cell1", help="the cell to show")
    p.add_argument(
        "--listen",
        default="127.0.0.1:8080",
        help="HOST:PORT of the web page (loopback unless told otherwise: anyone who reaches it commands the cell)",
    )
    p.add_argument("--timeout-s", type=float, default=5.0, help="how long a command waits for the controller")
    p.add_argument("--zenoh-config", default=None, metavar="FILE", help=ZENOH_CONFIG_HELP)
    p.set_defaults(func=panel_command)


def panel_command(args: argparse.Namespace) -> int:
    """Serve the panel until Ctrl-C."""
    from scoopcell.app.panel.bridge import PanelBridge
    from scoopcell.app.panel.server import parse_listen, serve_panel

    try:
        host, port = parse_listen(args.listen)
    except ValueError as e:
        to_stderr(f"scoopcell panel: {e}")
        return EXIT_BAD_INPUT
    bridge = PanelBridge(args.connect, args.cell_id, timeout_s=args.timeout_s, zenoh_config=args.zenoh_config)
    try:
        serve_panel(bridge, host, port, say=to_stderr)
    finally:
        bridge.close()
    return EXIT_OK
