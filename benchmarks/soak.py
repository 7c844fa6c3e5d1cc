"""A day of orders: ≥ 100 one-item tray orders through ``scoopcell serve`` against
``scoopcell sim`` (both processes, loopback), each judged by the physics on its own, with seeded
random faults; prints one JSON object.

- orders: orders started; orders_done_or_reported: those that ended with a summary (done, or
  what was not done and why) — a resumed order counts once.
- false_claims: items the controller counted "placed" in an order beyond what the physics
  (``sim/items``, before and after the order) found newly in that order's target.
- wrong_results: orders whose own ``success`` disagrees with the physics (every line's items
  newly in its target, nothing extra).
- faults_injected / faults_surfaced: faults sent (a device node vanishing, stale camera frames,
  a gripper motor error, the controller killed with SIGKILL and started again) and those the
  supervisor saw (the cell in ``fault``, a fault event, or for a kill the run folder resumed).
- events_lost: events written to the orders' ``events.jsonl`` that the supervisor's
  subscriber did not receive (a killed controller's last, unsent events are not counted).
- rss_growth_mb_per_order: the sim's and the controller's resident memory, the slope of a
  least-squares line through one sample per order (MB per order; a restarted controller
  starts a new segment).

Every ``--restock-every`` orders the kitchen clears the tray and refills the pans
(``sim/restock``), and the next order tells the service what the pans now hold.

Usage: .venv/bin/python benchmarks/soak.py [--orders 100] [--fault-rate 0.3] [--seed 1]
"""

from __future__ import annotations

import argparse
import json
import signal
import subprocess
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import zenoh  # noqa: E402

from tests.peers.zenoh_helpers import free_port  # noqa: E402
from tests.supervision import peer, start_service, start_sim_and_service, stop, task_file  # noqa: E402

STOCK = {
    "bin_table": {"item": "meatball", "count": 6},
    "bin_mid_shelf": {"item": "meatball", "count": 5},
    "bin_top_shelf": {"item": "meatball", "count": 5},
}
TARGETS = ("plate", "bowl", "glass")
FAULTS = (  # (device, sim/fault name); "kill" is the controller killed with SIGKILL
    ("arm", "vanish"),
    ("gripper", "vanish"),
    ("camera", "vanish"),
    ("ft", "vanish"),
    ("camera", "stale_frames"),
    ("gripper", "motor_error"),
    ("controller", "kill"),
)
ORDER_TIMEOUT_S = 180.0


@dataclass
class SoakCell:
    """The sim and serve processes, a supervisor on the service, a lab session on the sim."""

    tmp: Path
    task: Path
    p_sim: int
    p_srv: int
    procs: list[subprocess.Popen[bytes]]
    sup: zenoh.Session
    lab: zenoh.Session
    events: list[dict[str, Any]] = field(default_factory=list)
    serve_starts: int = 1
    _sub: Any = None

    def subscribe(self) -> None:
        """The supervisor's subscriber on ``events`` (every event, in arrival order)."""
        self._sub = self.sup.declare_subscriber(
            "scoopcell/cell1/events", lambda s: self.events.append(json.loads(s.payload.to_bytes()))
        )

    def get(
        self, session: zenoh.Session, key: str, body: Any = None, timeout_s: float = 10.0
    ) -> dict[str, Any]:
        """One query's JSON reply (AssertionError when nothing answers)."""
        payload = json.dumps(body).encode() if body is not None else b""
        for r in session.get(f"scoopcell/cell1/{key}", payload=payload, timeout=timeout_s):
            if r.ok is not None:
                return json.loads(r.ok.payload.to_bytes())
        raise AssertionError(f"no reply on {key}")

    def cmd(self, verb: str, body: Any = None) -> dict[str, Any]:
        return self.get(self.sup, f"cmd/{verb}", body)

    def state(self) -> dict[str, Any]:
        return self.get(self.sup, "state")

    def where(self) -> dict[str, str]:
        """Each item's container (or gripper/dropped), by the physics."""
        return {i["name"]: i["where"] for i in self.get(self.lab, "sim/items")["items"]}

    def restart_controller(self) -> None:
        """SIGKILL the controller and start it again on the same port."""
        serve = self.procs[1]
        serve.send_signal(signal.SIGKILL)
        serve.wait(10)
        self.serve_starts += 1
        self.procs[1] = start_service(
            self.tmp, self.task, self.p_sim, self.p_srv, log_name=f"serve{self.serve_starts}.log"
        )
        self.sup.close()  # a fresh supervisor session: no waiting on zenoh's reconnect
        self.sup = peer(None, [self.p_srv])
        self.subscribe()
        deadline = time.monotonic() + 20
        while not all(d["present"] for d in self.state()["devices"].values()):
            assert time.monotonic() < deadline, "devices never present after the restart"
            time.sleep(0.1)

    def close(self) -> None:
        self.sup.close()
        self.lab.close()
        for p in reversed(self.procs):
            stop(p)


def start_cell(tmp: Path) -> SoakCell:
    task = task_file(tmp, STOCK, [{"item": "meatball", "count": 1, "target": "plate"}])
    p_sim, p_srv = free_port(), free_port()
    procs = start_sim_and_service(tmp, task, p_sim, p_srv)
    cell = SoakCell(tmp, task, p_sim, p_srv, procs, peer(None, [p_srv]), peer(None, [p_sim]))
    cell.subscribe()
    time.sleep(1.0)
    return cell


def rss_mb(pid: int) -> float:
    """Resident memory of process ``pid`` (MB, from /proc)."""
    for line in Path(f"/proc/{pid}/status").read_text().splitlines():
        if line.startswith("VmRSS:"):
            return int(line.split()[1]) / 1024.0
    return float("nan")


@dataclass
class OrderOutcome:
    """One order, as the controller said and as the physics found."""

    run_id: str | None
    reported: bool  # ended with a summary, or was refused with a reason
    claimed: int = 0  # items the controller counted placed
    newly_placed: int = 0  # items the physics found newly in the order's target
    other_moves: int = 0  # items newly in any other target
    said_success: bool | None = None
    fault: str | None = None
    surfaced: bool = True
    received: list[dict[str, Any]] = field(default_factory=list)
    t_kill: float | None = None
    refusal: str | None = None


def order_body(k: int, restocked: bool) -> dict[str, Any]:
    """Order ``k``: one meatball into the plate, bowl or glass in turn (with the pans' new
    stock after a restock)."""
    body: dict[str, Any] = {"order": [{"item": "meatball", "count": 1, "target": TARGETS[k % len(TARGETS)]}]}
    if restocked:
        body["sources"] = STOCK
    return body


def inject(cell: SoakCell, fault: tuple[str, str], run_dir: Path, out: OrderOutcome) -> None:
    """Send one fault; a killed controller is started again and its run resumed."""
    device, kind = fault
    if kind != "kill":
        r = cell.get(cell.lab, "sim/fault", {"device": device, "fault": kind})
        assert r["ok"], r
        return
    out.t_kill = time.time()
    cell.restart_controller()
    if (run_dir / "summary.json").exists():
        out.surfaced = cell.state()["state"] in ("idle", "done")  # nothing to resume
        return
    reply = cell.cmd("start", {"resume": str(run_dir)})
    out.surfaced = bool(reply.get("ok"))


def surfaced_in(events: list[dict[str, Any]], device: str) -> bool:
    """Whether the supervisor was told of the device's fault (a device event saying it is not
    well, or a cell fault naming it)."""
    for e in events:
        if (
            e.get("kind") == "device"
            and e.get("device") == device
            and not (e.get("present") and not e.get("error"))
        ):
            return True
        if e.get("kind") == "fault" and device in str(e.get("error", "")):
            return True
    return False


def wait_order(
    cell: SoakCell, run_id: str, fault: tuple[str, str] | None, delay_s: float, out: OrderOutcome
) -> None:
    """Until the order's summary is in the state: inject the fault after ``delay_s``, clear it
    once the supervisor has been told, resume a cell left in fault."""
    n0 = len(cell.events)
    run_dir = cell.tmp / "runs" / run_id
    t_inject = time.monotonic() + delay_s
    injected, cleared = fault is None, fault is None
    deadline = time.monotonic() + ORDER_TIMEOUT_S
    while time.monotonic() < deadline:
        if fault is not None and not injected and time.monotonic() >= t_inject:
            inject(cell, fault, run_dir, out)
            injected = True
            cleared = fault[1] == "kill"
        if injected and not cleared and fault is not None and surfaced_in(cell.events[n0:], fault[0]):
            out.surfaced = True
            time.sleep(0.3)
            assert cell.get(cell.lab, "sim/fault", {"device": fault[0], "fault": "clear"})["ok"]
            cleared = True
        st = cell.state()
        if st["state"] == "fault" and cleared:
            time.sleep(0.5)  # the device's health reaches the watch first
            cell.cmd("resume")
        elif (
            injected
            and cleared
            and (
                (st.get("last_summary") or {}).get("run_id") == run_id
                or (
                    st["state"] in ("idle", "done") and (run_dir / "summary.json").exists()
                )  # a restarted controller
            )
        ):
            out.reported = True
            return
        time.sleep(0.05)


def run_order(
    cell: SoakCell, k: int, restocked: bool, fault: tuple[str, str] | None, delay_s: float
) -> OrderOutcome:
    """Order ``k`` from start to its summary (with ``fault`` injected), judged by the physics."""
    before = cell.where()
    n0 = len(cell.events)
    reply = cell.cmd("start", order_body(k, restocked))
    if not reply.get("ok"):
        return OrderOutcome(None, reported=bool(reply.get("error")), refusal=reply.get("error"))
    out = OrderOutcome(reply["run_id"], reported=False, fault=None if fault is None else "/".join(fault))
    out.surfaced = fault is None
    wait_order(cell, out.run_id, fault, delay_s, out)
    time.sleep(0.5)  # the last events on their way
    out.received = cell.events[n0:]
    if not out.reported:
        return out
    target = TARGETS[k % len(TARGETS)]
    after = cell.where()
    moved = [n for n, w in after.items() if w != before.get(n) and w in TARGETS]
    out.newly_placed = sum(after[n] == target for n in moved)
    out.other_moves = len(moved) - out.newly_placed
    summary = json.loads((cell.tmp / "runs" / out.run_id / "summary.json").read_text())
    out.claimed = sum(line["controller_placed"] for line in summary["order"])
    out.said_success = bool(summary["success"])
    return out


def events_lost(runs: Path, out: OrderOutcome) -> int:
    """Events of the order's run folder its supervisor did not receive (those a killed
    controller wrote in its last second are not counted: they may never have been sent)."""
    if out.run_id is None:
        return 0
    seqs = {e.get("seq") for e in out.received}
    lost = 0
    for line in (runs / out.run_id / "events.jsonl").read_text().splitlines():
        e = json.loads(line)
        if out.t_kill is not None and out.t_kill - 1.0 <= e["wall_time"] <= out.t_kill:
            continue
        lost += e["seq"] not in seqs
    return lost


def growth_mb_per_order(samples: list[tuple[int, int, float]]) -> float:
    """The largest least-squares slope (MB per order) over each process segment of ≥ 5 samples
    ``(segment, order index, rss_mb)``; after its first 3 orders (start-up caches)."""
    slopes = []
    for seg in {s for s, _, _ in samples}:
        pts = [(k, mb) for s, k, mb in samples if s == seg][3:]
        if len(pts) >= 5:
            x, y = np.array(pts).T
            slopes.append(float(np.polyfit(x, y, 1)[0]))
    return round(max(slopes), 3) if slopes else float("nan")


def figures(
    outcomes: list[OrderOutcome], runs: Path, rss: dict[str, list[tuple[int, int, float]]]
) -> dict[str, Any]:
    """The printed figures (see the module doc)."""
    ran = [o for o in outcomes if o.run_id is not None]
    physics_ok = [o.newly_placed == 1 and o.other_moves == 0 for o in ran]  # each order: one item
    return {
        "orders": len(outcomes),
        "orders_done_or_reported": sum(o.reported for o in outcomes),
        "orders_refused": sum(o.run_id is None for o in outcomes),
        "orders_placed_by_physics": sum(physics_ok),
        "false_claims": sum(max(0, o.claimed - o.newly_placed) for o in ran),
        "wrong_results": sum(
            o.reported and o.said_success != ok for o, ok in zip(ran, physics_ok, strict=True)
        ),
        "faults_injected": sum(o.fault is not None for o in outcomes),
        "faults_surfaced": sum(o.fault is not None and o.surfaced for o in outcomes),
        "events_lost": sum(events_lost(runs, o) for o in ran),
        "rss_growth_mb_per_order": max(growth_mb_per_order(v) for v in rss.values()),
        "rss_mb_end": {k: round(v[-1][2], 1) for k, v in rss.items() if v},
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--orders", type=int, default=100)
    ap.add_argument("--fault-rate", type=float, default=0.3, help="chance an order gets a fault (0: none)")
    ap.add_argument("--restock-every", type=int, default=12, help="orders between restocks")
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument(
        "--stock", type=json.loads, default=None, help="the pans' stock as JSON (default: 16 meatballs)"
    )
    args = ap.parse_args()
    if args.stock is not None:
        STOCK.clear()
        STOCK.update(args.stock)
    rng = np.random.default_rng(args.seed)
    tmp = Path(tempfile.mkdtemp(prefix="scoopcell-soak-"))
    cell = start_cell(tmp)
    outcomes: list[OrderOutcome] = []
    rss: dict[str, list[tuple[int, int, float]]] = {"sim": [], "controller": []}
    t0 = time.monotonic()
    try:
        for k in range(args.orders):
            restocked = k > 0 and k % args.restock_every == 0
            if restocked:
                r = cell.get(cell.lab, "sim/restock", {"sources": STOCK, "seed": args.seed * 1000 + k})
                assert r["ok"], r
            fault = FAULTS[int(rng.integers(len(FAULTS)))] if rng.random() < args.fault_rate else None
            out = run_order(cell, k, restocked, fault, float(rng.uniform(0.2, 2.5)))
            outcomes.append(out)
            rss["sim"].append((0, k, rss_mb(cell.procs[0].pid)))
            rss["controller"].append((cell.serve_starts, k, rss_mb(cell.procs[1].pid)))
            print(
                f"[{time.monotonic() - t0:6.0f} s] order {k}: {out.run_id or 'refused: ' + str(out.refusal)}"
                f" fault={out.fault} surfaced={out.surfaced} claimed={out.claimed}"
                f" physics={out.newly_placed}+{out.other_moves} said_success={out.said_success}",
                file=sys.stderr,
                flush=True,
            )
    finally:
        cell.close()
    result = figures(outcomes, tmp / "runs", rss)
    result["wall_s"] = round(time.monotonic() - t0, 1)
    result["runs_dir"] = str(tmp / "runs")
    print(json.dumps(result))


if __name__ == "__main__":
    main()
