"""Move the simulated arm and gripper of a running ``scoopcell sim`` through zenoh clients.

terminal 1: .venv/bin/scoopcell sim config/cells/dsg_ur5.yaml --listen tcp/127.0.0.1:7447
terminal 2: .venv/bin/python examples/move_via_zenoh.py --connect tcp/127.0.0.1:7447
"""

from __future__ import annotations

import argparse

import numpy as np
import zenoh

from scoopcell.app.tray.sim_service import connect_cell
from scoopcell.behaviors.top_down import T_world_tcp_down
from scoopcell.devices.zenoh_config import ZenohSettings, make_zenoh_config


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--connect", default="tcp/127.0.0.1:7447", help="zenoh endpoint of the sim process")
    ap.add_argument("--cell-id", default="cell1")
    args = ap.parse_args()
    conf = make_zenoh_config(ZenohSettings(listen=["tcp/127.0.0.1:0"], connect=[args.connect]))
    with zenoh.open(conf) as session:
        cell = connect_cell(session, args.cell_id)
        print("TCP at", np.round(cell.arm.tcp_pose()[:3, 3], 3).tolist())
        r = cell.arm.move_to_pose(T_world_tcp_down((0.50, -0.20, 0.15), 0.0))
        print("moved:", r.status, "TCP at", np.round(r.T_world_tcp[:3, 3], 3).tolist())
        print("opened to", round(cell.gripper.open(0.08).opening_m, 3), "m")
        print("closed to", round(cell.gripper.close().opening_m, 3), "m")
        cell.disconnect()


if __name__ == "__main__":
    main()
