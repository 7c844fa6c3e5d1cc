"""The cell service under load: one order while other processes query ``cmd/status`` at ≥ 500/s
and hold 20 subscribers on ``state`` and ``events``; prints one JSON object.

- status_qps: status queries answered per second during the loaded order (all flooders).
- status_p50_ms, status_p99_ms: their round trips.
- cycle_ratio: the loaded orders' median wall time against the unloaded orders' (``--pairs``
  pairs, unloaded then loaded, each order on the same scene: before each, ``sim/restock`` with
  the same seed refills the bin and the order tells the service so). orders_sim_s gives each
  order's simulated time: equal work, loaded or not, is what makes the ratio about the load.
- events_lost: events of the loaded order in its events.jsonl that this supervisor's subscriber
  did not receive on ``events``.
- cpu_cores_used: the cores each process kept busy during the loaded order (CPU seconds per
  wall second), beside ``cores``: where the flooders and subscribers take what the sim needs,
  the cycle ratio measures the machine, not the controller.
- state_samples_per_subscriber: what each state subscriber received while it was up (state is
  published on change only, not once per status query).

``scoopcell sim`` and ``scoopcell serve`` run as processes on loopback, as do the flooders and
the subscribers. By default (``--realtime 1``) the sim moves at the pace of a real arm, and the
cycle ratio shows what the load costs the cell's cycle; with ``--realtime 0`` the sim takes
every cycle it gets, and the ratio shows the five processes sharing the machine's cores.

Usage: .venv/bin/python benchmarks/service_load.py [--rate 600] [--pairs 3] [--realtime 1 | 0]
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


SCENE = {"bin_table": {"item": "meatball", "count": 3}}


def order(sup: zenoh.Session, sim: zenoh.Session) -> tuple[float, str]:
    """The scene set anew (the same three meatballs in the bin), then one one-item order from
    start to its summary: wall seconds and the run id."""
    restock = json.dumps({"sources": SCENE, "seed": 0}).encode()
    reply = json.loads(
        next(
            iter(sim.get("scoopcell/cell1/sim/restock", payload=restock, timeout=20.0))
        ).ok.payload.to_bytes()
    )
    assert "spawned" in reply, reply
    body = json.dumps(
        {"order": [{"item": "meatball", "count": 1, "target": "plate"}], "sources": SCENE}
    ).encode()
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


def start_cell(tmp: Path, realtime: float | None) -> tuple[list[subprocess.Popen[bytes]], int, int]:
    """``scoopcell sim`` (paced to ``realtime`` × the wall clock, or as fast as it goes) and
    ``scoopcell serve`` on loopback (three meatballs in the bin): the processes, the sim's and
    the service's ports."""
    task = task_file(tmp, SCENE, [{"item": "meatball", "count": 1, "target": "plate"}])
    p_sim, p_srv = free_port(), free_port()
    pace = ("--realtime", str(realtime)) if realtime else ()
    return start_sim_and_service(tmp, task, p_sim, p_srv, sim_args=pace), p_sim, p_srv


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
    ap.add_argument("--pairs", type=int, default=3, help="unloaded + loaded orders to compare")
    ap.add_argument("--flood", type=int, default=None, help=argparse.SUPPRESS)
    ap.add_argument("--subscribe", type=int, default=None, help=argparse.SUPPRESS)
    ap.add_argument(
        "--realtime",
        type=float,
        default=1.0,
        help="pace the sim to this factor of the wall clock, as a real arm moves; 0: as fast as the CPU allows",
    )
    args = ap.parse_args()
    if args.flood:
        return flood(args.flood, args.rate / FLOODERS)
    if args.subscribe:
        return subscribe(args.subscribe)
    tmp = Path(tempfile.mkdtemp(prefix="scoopcell-load-"))
    procs, p_sim, p_srv = start_cell(tmp, args.realtime or None)
    sup, sim = peer(None, [p_srv]), peer(None, [p_sim])
    events: list[dict] = []
    sub = sup.declare_subscriber(
        "scoopcell/cell1/events", lambda s: events.append(json.loads(s.payload.to_bytes()))
    )
    unloaded: list[float] = []
    loaded: list[dict[str, Any]] = []
    try:
        time.sleep(2.0)
        order(sup, sim)  # a warm-up: the first order starts from the cell's start-up pose
        for _ in range(args.pairs):
            unloaded.append(order(sup, sim)[0])
            loaded.append(measure_loaded(sup, sim, procs, p_srv, args.rate, events))
    finally:
        sub.undeclare()
        sup.close()
        sim.close()
        for p in reversed(procs):
            stop(p)
    print(json.dumps(figures(tmp, unloaded, loaded, events, args.realtime)))


def measure_loaded(
    sup: zenoh.Session,
    sim: zenoh.Session,
    procs: list[subprocess.Popen[bytes]],
    p_srv: int,
    rate: float,
    events: list[dict],
) -> dict[str, Any]:
    """One order with the flooders and subscribers running: its wall seconds and run id, the
    status round trips during it, the subscribers' counts, the events that came during it and
    the cores each process kept busy."""
    helpers = start_load(p_srv, rate)
    try:
        time.sleep(1.0)
        n_before = len(events)
        w0 = time.time()
        named = {"sim": procs[0].pid, "serve": procs[1].pid, "subscribers": helpers[-1].pid}
        c0 = {k: cpu_s(v) for k, v in named.items()}
        f0 = sum(cpu_s(h.pid) for h in helpers[:FLOODERS])
        wall_s, run_id = order(sup, sim)
        w1 = time.time()
        cpu = {k: round((cpu_s(v) - c0[k]) / (w1 - w0), 2) for k, v in named.items()}
        cpu["flooders"] = round((sum(cpu_s(h.pid) for h in helpers[:FLOODERS]) - f0) / (w1 - w0), 2)
        time.sleep(0.5)
        got = events[n_before:]
    finally:
        outputs = stop_load(helpers)
    times = [ms for out in outputs[:FLOODERS] for t, ms in out if w0 <= t <= w1]  # during the order
    return {
        "wall_s": wall_s,
        "run_id": run_id,
        "times_ms": times,
        "qps": len(times) / (w1 - w0),
        "state_samples": statistics.median(outputs[FLOODERS][0::2]),
        "seqs": {e.get("seq") for e in got},
        "cpu": cpu,
    }


def figures(
    tmp: Path, unloaded: list[float], loaded: list[dict[str, Any]], events: list[dict], realtime: float | None
) -> dict[str, Any]:
    """The benchmark's JSON figures from the orders' measurements and run folders."""
    runs = sorted((tmp / "runs").iterdir())[1:]  # by start time: warm-up, unloaded, loaded, ...
    sim_s = [json.loads((r / "summary.json").read_text()).get("sim_time_s") for r in runs]
    times = [ms for m in loaded for ms in m["times_ms"]]
    lost = 0
    for m in loaded:
        written = (tmp / "runs" / m["run_id"] / "events.jsonl").read_text().splitlines()
        lost += sum(json.loads(line)["seq"] not in m["seqs"] for line in written)
    return {
        "status_qps": round(min(m["qps"] for m in loaded), 1),
        "status_p50_ms": round(statistics.median(times), 2),
        "status_p99_ms": round(statistics.quantiles(times, n=100)[98], 2),
        "cycle_ratio": round(statistics.median(m["wall_s"] for m in loaded) / statistics.median(unloaded), 3),
        "unloaded_orders_s": [round(w, 2) for w in unloaded],
        "loaded_orders_s": [round(m["wall_s"], 2) for m in loaded],
        "orders_sim_s": sim_s,  # unloaded, loaded, unloaded, loaded, ...
        "events_lost": lost,
        # over the whole time the subscribers were up
        "state_samples_per_subscriber": statistics.median(m["state_samples"] for m in loaded),
        "sim_paced_to": realtime or None,
        # cores each process kept busy during the (last) loaded order (this machine: os.cpu_count())
        "cpu_cores_used": loaded[-1]["cpu"],
        "cores": os.cpu_count(),
    }


if __name__ == "__main__":
    main()
