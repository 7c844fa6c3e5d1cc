"""Benchmark of the cell service on loopback (sim nodes, the controller and a supervisor on
three zenoh sessions in one process); prints one JSON object.

- status_roundtrip_ms: median of ``cmd/status`` queries from the supervisor (JSON both ways).
- refused_roundtrip_ms: median of a malformed ``cmd/start`` (refused with a reason).
- fault_latency_ms: from a device node's withdrawal (``sim/fault vanish``) to the supervisor
  seeing ``state == fault`` (median over the arm, gripper and camera, one order each).
- arm_stopped_after_ms: from the supervisor seeing the fault to the sim arm at rest.
- order_wall_s: wall time of the one-item order with the fault and its ``resume``.

Usage: .venv/bin/python benchmarks/service.py [--calls N]
"""

from __future__ import annotations

import argparse
import json
import socket
import statistics
import sys
import tempfile
import time
from collections.abc import Callable
from pathlib import Path

import numpy as np
import zenoh

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from scoopcell.app.tray.run import fill_sources, items_report  # noqa: E402
from scoopcell.app.tray.service import TrayCellService as CellService  # noqa: E402
from scoopcell.app.tray.sim_service import serve_sim_cell  # noqa: E402
from scoopcell.app.tray.task import load_task  # noqa: E402
from scoopcell.devices.zenoh_config import ZenohSettings, make_zenoh_config  # noqa: E402
from scoopcell.sim_cell.tray.cell import build_sim_cell  # noqa: E402

ORDER = [{"item": "meatball", "count": 1, "target": "plate"}]


def free_port() -> int:
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def peer(listen: int | None, connect: list[int]) -> zenoh.Session:
    """A loopback zenoh peer."""
    z = ZenohSettings(
        listen=[f"tcp/127.0.0.1:{listen or 0}"], connect=[f"tcp/127.0.0.1:{p}" for p in connect]
    )
    return zenoh.open(make_zenoh_config(z))


def ask(session: zenoh.Session, key: str, payload: bytes = b"") -> dict:
    """One query; the first reply as JSON."""
    for r in session.get(key, payload=payload, timeout=10.0):
        if r.ok is not None:
            return json.loads(r.ok.payload.to_bytes())
    raise RuntimeError(f"no reply on {key}")


def wait(session: zenoh.Session, pred: Callable[[dict], bool], timeout_s: float = 60.0) -> dict:
    """Poll ``state`` until ``pred`` holds."""
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        st = ask(session, "scoopcell/cell1/state")
        if pred(st):
            return st
        time.sleep(0.001)
    raise RuntimeError("timed out")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=300)
    args = ap.parse_args()
    tmp = Path(tempfile.mkdtemp(prefix="scoopcell-bench-"))
    resolved = load_task(ROOT / "config/tasks/tray_assembly.yaml")
    task = resolved.task.model_copy(update={"runs_dir": str(tmp / "runs")})
    cell = resolved.cell
    figures: dict[str, float] = {}
    fault_ms, stop_ms, wall_s = [], [], []
    for device in ("arm", "gripper", "camera"):
        sources = {"bin_table": task.sources["bin_table"].model_copy(update={"count": 1, "layout": "free"})}
        t = task.model_copy(update={"sources": sources, "order": task.order[:1]})
        r = type(resolved)(resolved.path, t, cell, resolved.items, resolved.cell_path, resolved.items_path)
        sim = build_sim_cell(cell, resolved.items, seed=t.seed)
        spawned = [
            i
            for got in fill_sources(sim.world, t.sources, cell, np.random.default_rng(t.seed)).values()
            for i in got
        ]
        p_sim, p_ctl = free_port(), free_port()
        s_sim = peer(p_sim, [])
        served = serve_sim_cell(s_sim, cell.cell_id, sim)
        served.serve_control(lambda sim=sim, spawned=spawned: items_report(sim.world, spawned, cell))
        s_ctl = peer(p_ctl, [p_sim])
        service = CellService(r, s_ctl, tmp / "runs")
        s_sup, s_lab = peer(None, [p_ctl]), peer(None, [p_sim])
        try:
            wait(s_sup, lambda s: all(d["present"] for d in s["devices"].values()))
            if device == "arm":  # command round trips, once
                for name, payload in (("status", b""), ("refused", b'{"order": "soup"}')):
                    verb = "status" if name == "status" else "start"
                    times = []
                    for _ in range(args.calls):
                        t0 = time.perf_counter()
                        ask(s_sup, f"scoopcell/cell1/cmd/{verb}", payload)
                        times.append((time.perf_counter() - t0) * 1e3)
                    figures[f"{name}_roundtrip_ms"] = round(statistics.median(times), 3)
            t_order = time.perf_counter()
            ask(s_sup, "scoopcell/cell1/cmd/start", json.dumps({"order": ORDER}).encode())
            wait(s_sup, lambda s: s["state"] in ("running_pick", "running_lift"))
            t0 = time.perf_counter()
            ask(
                s_lab, "scoopcell/cell1/sim/fault", json.dumps({"device": device, "fault": "vanish"}).encode()
            )
            wait(s_sup, lambda s: s["state"] == "fault")
            t1 = time.perf_counter()
            while sim.arm.moving:
                time.sleep(0.0005)
            t2 = time.perf_counter()
            fault_ms.append((t1 - t0) * 1e3)
            stop_ms.append((t2 - t1) * 1e3)
            ask(s_lab, "scoopcell/cell1/sim/fault", json.dumps({"device": device, "fault": "clear"}).encode())
            wait(s_sup, lambda s, d=device: s["devices"][d]["present"])
            ask(s_sup, "scoopcell/cell1/cmd/resume")
            wait(s_sup, lambda s: s["last_summary"] is not None, 120)
            wall_s.append(time.perf_counter() - t_order)
        finally:
            service.close()
            service.wait_idle(10)
            served.close()
            for s in (s_lab, s_sup, s_ctl, s_sim):
                s.close()
            sim.close()
    figures["fault_latency_ms"] = round(statistics.median(fault_ms), 2)
    figures["fault_latency_ms_max"] = round(max(fault_ms), 2)
    figures["arm_stopped_after_ms"] = round(max(stop_ms), 2)
    figures["order_wall_s"] = round(statistics.median(wall_s), 2)
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
