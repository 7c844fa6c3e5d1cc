"""Benchmark of the zenoh device transport on loopback; prints one JSON object.

- rpc_roundtrip_us: median of a no-op device call (``ping``) through our ArmClient to a node
  in its own process, as a device node runs (``scoopcell device``, ``scoopcell sim``).
- raw_get_roundtrip_us: median of a bare zenoh ``get`` to a bare queryable in that process, on
  a key of the same shape (``scoopcell/bench/dev/raw/rpc/*``: the key's length alone costs
  10–20 µs a round trip), same sessions, interleaved call by call with the RPCs.
- overhead_ratio: their ratio (target ≤ 1.2).
- *_in_process: the same with node and client in this one interpreter (as ``scoopcell run``
  and the campaigns run the simulated devices), where their Python shares one GIL.
- frame_latency_ms: a 1280×1024 camera frame from the node's publish to the client's decoded
  image (median; JPEG encode is before the publish stamp, decode is counted).

Usage: .venv/bin/python benchmarks/zenoh_rpc.py [--calls N]
"""

from __future__ import annotations

import argparse
import json
import statistics
import subprocess
import sys
import threading
import time
from pathlib import Path

import numpy as np
import zenoh

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from scoopcell.devices.interfaces import CameraIntrinsics, Frame  # noqa: E402
from scoopcell.devices.zenoh_client import ArmClient, decode_frame  # noqa: E402
from scoopcell.devices.zenoh_config import loopback_settings, make_zenoh_config  # noqa: E402
from scoopcell.devices.zenoh_node import DeviceNode, encode_frame  # noqa: E402


def free_port() -> int:
    """A TCP port on 127.0.0.1 that was free a moment ago."""
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


RAW_KEY = "scoopcell/bench/dev/raw/rpc/*"  # a bare queryable where a node's RPCs would be
RAW_PING = "scoopcell/bench/dev/raw/rpc/ping"


class IdleArm:
    """A backend that is never called: ``ping`` is answered by the node itself."""


def serve_node(port: int) -> None:
    """Child: a node (answering ``ping`` itself) and a bare queryable on ``port`` until killed."""
    session = zenoh.open(make_zenoh_config(loopback_settings(listen_port=port)))
    node = DeviceNode(session, "bench", "arm", "arm", IdleArm(), state_period_s=None)
    raw_q = session.declare_queryable(RAW_KEY, lambda q: (q.reply(q.key_expr, b'{"ok":true}'), q.drop()))
    print("ready", flush=True)
    threading.Event().wait()
    del node, raw_q


def round_trips(client_s: zenoh.Session, calls: int) -> tuple[float, float]:
    """Median µs of ``ping`` through ArmClient and of a bare get, interleaved."""
    arm = ArmClient(client_s, "bench", "arm")
    assert arm.wait_alive(5.0), "the node did not come up"
    time.sleep(0.3)
    for _ in range(100):  # warm up both paths
        arm.call("ping")
        list(client_s.get(RAW_PING, payload=b"{}", timeout=2.0))
    rpc, raw = [], []
    for _ in range(calls):
        t0 = time.perf_counter()
        arm.call("ping")
        rpc.append(time.perf_counter() - t0)
        t0 = time.perf_counter()
        list(client_s.get(RAW_PING, payload=b'{"args":{}}', timeout=2.0))
        raw.append(time.perf_counter() - t0)
    arm.disconnect()
    return statistics.median(rpc) * 1e6, statistics.median(raw) * 1e6


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--calls", type=int, default=2000)
    ap.add_argument("--node", type=int, default=None, help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.node:
        return serve_node(args.node)
    port = free_port()
    child = subprocess.Popen(
        [sys.executable, __file__, "--node", str(port)], stdout=subprocess.PIPE, text=True
    )
    try:
        assert child.stdout is not None and child.stdout.readline().strip() == "ready"
        client_s = zenoh.open(make_zenoh_config(loopback_settings(connect_port=port)))
        r, g = round_trips(client_s, args.calls)
        client_s.close()
    finally:
        child.kill()
        child.wait()

    # In one interpreter: node and client sessions in this process.
    port = free_port()
    node_s = zenoh.open(make_zenoh_config(loopback_settings(listen_port=port)))
    client_s = zenoh.open(make_zenoh_config(loopback_settings(connect_port=port)))
    node = DeviceNode(node_s, "bench", "arm", "arm", IdleArm(), state_period_s=None)
    raw_q = node_s.declare_queryable(RAW_KEY, lambda q: (q.reply(q.key_expr, b'{"ok":true}'), q.drop()))
    r_in, g_in = round_trips(client_s, args.calls)

    # Frames: 1280x1024 through a publisher/subscriber pair, publish stamp in the attachment.
    rng = np.random.default_rng(0)
    base = rng.integers(0, 255, (1024 // 8, 1280 // 8, 3), dtype=np.uint8)
    img = np.kron(base, np.ones((8, 8, 1), np.uint8))  # a blocky, camera-like JPEG load
    intr = CameraIntrinsics(1280, 1024, 900.0, 900.0, 640.0, 512.0)
    latencies: list[float] = []
    got = threading.Event()

    def on_frame(s: zenoh.Sample) -> None:
        meta = json.loads(s.attachment.to_bytes())
        frame = decode_frame(s.payload.to_bytes(), s.attachment.to_bytes())
        assert frame.image_bgr.shape == (1024, 1280, 3)
        latencies.append(time.perf_counter() - meta["t_pub"])
        got.set()

    sub = client_s.declare_subscriber("bench/frame", on_frame)
    pub = node_s.declare_publisher("bench/frame", encoding=zenoh.Encoding.IMAGE_JPEG)
    time.sleep(0.5)
    for i in range(60):
        jpeg, meta = encode_frame(Frame(img, float(i), i, intr))
        m = json.loads(meta)
        m["t_pub"] = time.perf_counter()
        got.clear()
        pub.put(jpeg, attachment=json.dumps(m).encode())
        got.wait(2.0)
    sub.undeclare()
    pub.undeclare()
    raw_q.undeclare()
    node.close()
    client_s.close()
    node_s.close()
    print(
        json.dumps(
            {
                "rpc_roundtrip_us": round(r, 1),
                "raw_get_roundtrip_us": round(g, 1),
                "overhead_ratio": round(r / g, 3),
                "rpc_roundtrip_us_in_process": round(r_in, 1),
                "raw_get_roundtrip_us_in_process": round(g_in, 1),
                "overhead_ratio_in_process": round(r_in / g_in, 3),
                "frame_latency_ms": round(statistics.median(latencies[5:]) * 1e3, 2),
                "frames": len(latencies),
                "calls": args.calls,
            }
        )
    )


if __name__ == "__main__":
    main()
