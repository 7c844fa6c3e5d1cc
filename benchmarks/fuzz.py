"""Fuzzing at scale: ≥ 10,000 hypothesis-generated inputs per target, counted instead of asserted
(``tests/test_fuzz.py`` runs the same targets with a few hundred examples in ``make test``).

Targets: ``config`` (mangled cell files through ``load_cell``), ``rpc`` (random payloads to every
verb of every device node of a simulated cell, over zenoh on loopback), ``cmd`` (random payloads
to every ``cmd/*`` verb of a live cell service, in process). Per target it prints ``inputs``,
``crashes`` (an exception that is not a refusal, or a query with no reply), ``motions`` (the
world stepped during a refused input) and ``unexplained_replies`` (a refusal without a reason).
All but ``inputs`` must be 0.

Usage: .venv/bin/python benchmarks/fuzz.py [--inputs N] [--target config|rpc|cmd ...]
"""

from __future__ import annotations

import argparse
import json
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

import yaml  # noqa: E402
from hypothesis import HealthCheck, Phase, given, settings  # noqa: E402
from hypothesis import strategies as st  # noqa: E402

from scoopcell.app.config.loading import ConfigError, load_cell  # noqa: E402
from scoopcell.devices.rpc_schema import VERBS  # noqa: E402
from tests.conftest import CELL_FILE  # noqa: E402
from tests.supervision import in_process_cell, task_file  # noqa: E402
from tests.test_fuzz import JSON, mangled, payloads  # noqa: E402


def _settings(n: int) -> settings:
    return settings(
        max_examples=n,
        deadline=None,
        database=None,
        phases=[Phase.generate],
        suppress_health_check=list(HealthCheck),
    )


def fuzz_config(n: int, tmp: Path) -> dict[str, int]:
    good = yaml.safe_load(CELL_FILE.read_text())
    counts = {"inputs": 0, "crashes": 0, "motions": 0, "unexplained_replies": 0}

    @_settings(n)
    @given(
        st.lists(
            st.tuples(st.sampled_from(sorted(good)), st.sampled_from(["drop", "set", "nest"]), JSON),
            max_size=3,
        )
    )
    def run(edits: list[tuple[str, str, Any]]) -> None:
        counts["inputs"] += 1
        path = tmp / "cell.yaml"
        path.write_text(yaml.safe_dump(mangled(good, edits)))
        try:
            load_cell(path)
        except ConfigError as e:
            counts["unexplained_replies"] += str(path) not in str(e)
        except Exception:
            counts["crashes"] += 1

    run()
    return counts


def fuzz_rpc(n: int, tmp: Path) -> dict[str, int]:
    counts = {"inputs": 0, "crashes": 0, "motions": 0, "unexplained_replies": 0}
    task = task_file(
        tmp,
        {"bin_table": {"item": "meatball", "count": 1}},
        [{"item": "meatball", "count": 1, "target": "plate"}],
    )
    targets = [
        (dev, verb)
        for dev, kind in (("arm", "arm"), ("gripper", "gripper"), ("camera", "camera"), ("ft", "ft"))
        for verb in VERBS[kind]
    ]
    targets = [t for t in targets if t[1] not in ("stop",)] + [("arm", "bogus")]
    with in_process_cell(task) as c:
        assert c.sup.sim_session is not None  # the lab's session on the sim's own port

        @_settings(n)
        @given(st.sampled_from(targets), payloads())
        def run(target: tuple[str, str], raw: bytes) -> None:
            counts["inputs"] += 1
            dev, verb = target
            t0 = c.sim.world.time_s
            replies = list(
                c.sup.sim_session.get(f"scoopcell/cell1/dev/{dev}/rpc/{verb}", payload=raw, timeout=10.0)
            )  # type: ignore[union-attr]
            if not replies or replies[0].ok is None:
                counts["crashes"] += 1
                return
            try:
                reply = json.loads(replies[0].ok.payload.to_bytes())
            except (ValueError, UnicodeDecodeError):
                return  # a camera frame (JPEG): an accepted read
            if not reply.get("ok"):
                err = reply.get("error") or {}
                counts["unexplained_replies"] += not (isinstance(err, dict) and err.get("message"))
                if c.sim.world.time_s != t0:
                    counts["motions"] += 1

        run()
    return counts


def fuzz_cmd(n: int, tmp: Path) -> dict[str, int]:
    counts = {"inputs": 0, "crashes": 0, "motions": 0, "unexplained_replies": 0}
    verbs = ("start", "pause", "resume", "abort", "estop", "status", "confirm", "reset", "bogus")
    task = task_file(
        tmp,
        {"bin_table": {"item": "meatball", "count": 1}},
        [{"item": "meatball", "count": 1, "target": "plate"}],
    )
    with in_process_cell(task) as c:

        @_settings(n)
        @given(st.sampled_from(verbs), payloads())
        def run(verb: str, raw: bytes) -> None:
            counts["inputs"] += 1
            t0 = c.sim.world.time_s
            busy = c.service.controller.state_name not in ("idle", "done", "estopped", "fault", "paused")
            try:
                reply = c.service.handle(verb, raw)
            except Exception:
                counts["crashes"] += 1
                return
            if not reply["ok"]:
                counts["unexplained_replies"] += not (
                    isinstance(reply["error"], str) and len(reply["error"]) > 8
                )
                counts["motions"] += (not busy) and c.sim.world.time_s != t0

        run()
    return counts


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--inputs", type=int, default=10_000, help="inputs per target")
    p.add_argument("--target", action="append", choices=["config", "rpc", "cmd"], default=None)
    args = p.parse_args()
    out: dict[str, Any] = {}
    with tempfile.TemporaryDirectory() as d:
        for name in args.target or ["config", "rpc", "cmd"]:
            t0 = time.perf_counter()
            fn = {"config": fuzz_config, "rpc": fuzz_rpc, "cmd": fuzz_cmd}[name]
            (Path(d) / name).mkdir()
            out[name] = {**fn(args.inputs, Path(d) / name), "wall_s": round(time.perf_counter() - t0, 1)}
            print(f"{name}: {out[name]}", file=sys.stderr, flush=True)
    print(json.dumps(out))


if __name__ == "__main__":
    main()
