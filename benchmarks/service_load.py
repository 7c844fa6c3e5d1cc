"""The cell service under load: one order while other processes query ``cmd/status`` at ≥ 500/s
and hold 20 subscribers on ``state`` and ``events``; prints one JSON object.

- status_qps: status queries answered per second during the loaded order (all flooders).
- status_p50_ms, status_p99_ms: their round trips.
- cycle_ratio: the loaded order's wall time against the same order unloaded.
- events_lost: events of the loaded order in its events.jsonl that this supervisor's subscriber
  did not receive on ``events``.
- cpu_cores_used: the cores each process kept busy during the loaded order (CPU seconds per
  wall second), beside ``cores``: where the flooders and subscribers take what the sim needs,
  the cycle ratio measures the machine, not the controller.
- state_samples_per_subscriber: what each state subscriber received while it was up (state is
  published on change only, not once per status query), beside order_events (the order's events).

``scoopcell sim`` and ``scoopcell serve`` run as processes on loopback, as do the flooders and
the subscribers. With ``--realtime 1`` the sim moves at the pace of a real arm, and the
cycle ratio shows what the load costs the controller; without it the sim takes every cycle it
gets, and the ratio shows the five processes sharing the machine's cores.

Usage: .venv/bin/python benchmarks/service_load.py [--rate 600] [--realtime 1]
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import statistics
import subprocess
import sys
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import zenoh  # noqa: E402

from tests.peers.zenoh_helpers import free_port  # noqa: E402
from tests.supervision import peer, start_sim_and_service, stop, task_file  # noqa: E402

FLOODERS, SUBSCRIBERS = 2, 20


def flood(port: int, rate: float) -> None:
    """Child: ``cmd/status`` at ``rate`` per second until SIGTERM; prints the round trips (ms)."""
    done = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: done.set())
    s = peer(None, [port])
    times: list[tuple[float, float]] = []  # (wall clock s, round trip ms)
    period, t_next = 1.0 / rate, time.perf_counter()
    print("ready", flush=True)
    while not done.is_set():
        t0 = time.perf_counter()
        if any(r.ok is not None for r in s.get("scoopcell/cell1/cmd/status", timeout=5.0)):
            times.append((time.time(), (time.perf_counter() - t0) * 1e3))
        t_next += period
        time.sleep(max(0.0, t_next - time.perf_counter()))
    s.close()
    print(json.dumps(times), flush=True)


def subscribe(port: int) -> None:
    """Child: 20 subscribers (half on state, half on events) until SIGTERM; prints the counts."""
    done = threading.Event()
    signal.signal(signal.SIGTERM, lambda *_: done.set())
    s = peer(None, [port])
    counts = [0] * SUBSCRIBERS
    subs = []
    for k in range(SUBSCRIBERS):
        key = "scoopcell/cell1/state" if k % 2 == 0 else "scoopcell/cell1/events"
        subs.append(s.declare_subscriber(key, lambda _s, k=k: counts.__setitem__(k, counts[k] + 1)))
    print("ready", flush=True)
    done.wait()
    for sub in subs:
        sub.undeclare()
    s.close()
    print(json.dumps(counts), flush=True)


def order(sup: zenoh.Session, runs: Path, events: list[dict]) -> tuple[float, str]:
    """One one-item order from start to its summary: wall seconds and the run id."""
    body = json.dumps({"order": [{"item": "meatball", "count": 1, "target": "plate"}]}).encode()
    t0 = time.perf_counter()
    reply = json.loads(
        next(
            r for r in sup.get("scoopcell/cell1/cmd/start", payload=body, timeout=10.0)
        ).ok.payload.to_bytes()
    )
    assert reply["ok"], reply
    run_id = reply["run_id"]
    while True:
        st = json.loads(next(iter(sup.get("scoopcell/cell1/state", timeout=10.0))).ok.payload.to_bytes())
        if (st.get("last_summary") or {}).get("run_id") == run_id:
            return time.perf_counter() - t0, run_id
        time.sleep(0.05)


def start_cell(tmp: Path, realtime: float | None) -> tuple[list[subprocess.Popen[bytes]], int]:
    """``scoopcell sim`` (paced to ``realtime`` × the wall clock, or as fast as it goes) and
    ``scoopcell serve`` on loopback (three meatballs in the bin): the processes and the
    service's port."""
    task = task_file(
        tmp,
        {"bin_table": {"item": "meatball", "count": 3}},
        [{"item": "meatball", "count": 1, "target": "plate"}],
    )
    p_sim, p_srv = free_port(), free_port()
    pace = ("--realtime", str(realtime)) if realtime else ()
    return start_sim_and_service(tmp, task, p_sim, p_srv, sim_args=pace), p_srv


def start_load(port: int, rate: float) -> list[subprocess.Popen[str]]:
    """The flooders and the subscribers' process, each ready."""
    me = [sys.executable, __file__, "--rate", str(rate)]
    helpers = [
        subprocess.Popen([*me, "--flood", str(port)], stdout=subprocess.PIPE, text=True)
        for _ in range(FLOODERS)
    ]
    helpers.append(subprocess.Popen([*me, "--subscribe", str(port)], stdout=subprocess.PIPE, text=True))
    for h in helpers:
        assert h.stdout is not None and h.stdout.readline().strip() == "ready"
    return helpers


def stop_load(helpers: list[subprocess.Popen[str]]) -> list[Any]:
    """Stop the helpers; what each printed (round trips, or subscriber counts)."""
    outputs = []
    for h in helpers:
        h.send_signal(signal.SIGTERM)
        out, _ = h.communicate(timeout=30)
        outputs.append(json.loads(out.strip().splitlines()[-1]))
    return outputs


def cpu_s(pid: int) -> float:
    """CPU seconds (user + system) process ``pid`` has used (from /proc)."""
    fields = Path(f"/proc/{pid}/stat").read_text().rsplit(")", 1)[1].split()
    return (int(fields[11]) + int(fields[12])) / os.sysconf("SC_CLK_TCK")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--rate", type=float, default=600.0, help="status queries per second, all flooders")
    ap.add_argument("--flood", type=int, default=None, help=argparse.SUPPRESS)
    ap.add_argument("--subscribe", type=int, default=None, help=argparse.SUPPRESS)
    ap.add_argument(
        "--realtime",
        type=float,
        default=None,
        help="pace the sim to this factor of the wall clock, as a real arm moves (default: as fast as the CPU allows)",
    )
    args = ap.parse_args()
    if args.flood:
        return flood(args.flood, args.rate / FLOODERS)
    if args.subscribe:
        return subscribe(args.subscribe)
    tmp = Path(tempfile.mkdtemp(prefix="scoopcell-load-"))
    procs, p_srv = start_cell(tmp, args.realtime)
    sup = peer(None, [p_srv])
    events: list[dict] = []
    sub = sup.declare_subscriber(
        "scoopcell/cell1/events", lambda s: events.append(json.loads(s.payload.to_bytes()))
    )
    helpers: list[subprocess.Popen[str]] = []
    try:
        time.sleep(2.0)
        unloaded_s, _ = order(sup, tmp / "runs", events)
        helpers = start_load(p_srv, args.rate)
        time.sleep(1.0)
        n_before = len(events)
        w0 = time.time()
        named = {"sim": procs[0].pid, "serve": procs[1].pid, "flooders": None, "subscribers": helpers[-1].pid}
        c0 = {k: cpu_s(v) for k, v in named.items() if v}
        f0 = sum(cpu_s(h.pid) for h in helpers[:FLOODERS])
        loaded_s, run_id = order(sup, tmp / "runs", events)
        w1 = time.time()
        cpu = {k: round((cpu_s(v) - c0[k]) / (w1 - w0), 2) for k, v in named.items() if v}
        cpu["flooders"] = round((sum(cpu_s(h.pid) for h in helpers[:FLOODERS]) - f0) / (w1 - w0), 2)
        time.sleep(0.5)
        got = events[n_before:]
    finally:
        outputs = stop_load(helpers)
        sub.undeclare()
        sup.close()
        for p in reversed(procs):
            stop(p)
    times = [ms for out in outputs[:FLOODERS] for t, ms in out if w0 <= t <= w1]  # during the order
    written = (tmp / "runs" / run_id / "events.jsonl").read_text().splitlines()
    seqs = {e.get("seq") for e in got}
    figures = {
        "status_qps": round(len(times) / (w1 - w0), 1),
        "status_p50_ms": round(statistics.median(times), 2),
        "status_p99_ms": round(statistics.quantiles(times, n=100)[98], 2),
        "cycle_ratio": round(loaded_s / unloaded_s, 3),
        "unloaded_order_s": round(unloaded_s, 2),
        "loaded_order_s": round(loaded_s, 2),
        "events_lost": sum(json.loads(line)["seq"] not in seqs for line in written),
        # over the whole time the subscribers were up
        "state_samples_per_subscriber": statistics.median(outputs[FLOODERS][0::2]),
        "order_events": len(written),
        "sim_paced_to": args.realtime,
        # cores each process kept busy during the loaded order (this machine: os.cpu_count())
        "cpu_cores_used": cpu,
        "cores": os.cpu_count(),
    }
    print(json.dumps(figures))


if __name__ == "__main__":
    main()
