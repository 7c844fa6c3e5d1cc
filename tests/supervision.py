"""A supervisor's side of the cell service, for tests: a zenoh session of its own sending
``cmd/*`` queries, reading ``state`` and collecting ``events``; an in-process harness (a sim
cell served on one session, the CellService on another, the supervisor on a third) and a
helper to start ``scoopcell`` subprocesses."""

from __future__ import annotations

import json
import subprocess
import sys
import time
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import numpy as np
import yaml
import zenoh

from scoopcell.app.tray.run import fill_sources, items_report
from scoopcell.app.tray.service import TrayCellService as CellService
from scoopcell.app.tray.sim_process import restock
from scoopcell.app.tray.sim_service import ServedSimCell, serve_sim_cell
from scoopcell.app.tray.task import ResolvedTask, load_task
from scoopcell.devices.zenoh_config import ZenohSettings, make_zenoh_config
from scoopcell.sim_cell.tray.cell import SimCell, build_sim_cell
from tests.conftest import ROOT
from tests.peers.zenoh_helpers import free_port


def task_file(tmp_path: Path, sources: dict, order: list, seed: int = 1, **extra: Any) -> Path:
    """A task file in ``tmp_path`` on the default cell and items."""
    data = yaml.safe_load((ROOT / "config/tasks/tray_assembly.yaml").read_text())
    data.update(cell=str(ROOT / "config/cells/dsg_ur5.yaml"), items=str(ROOT / "config/items/food.yaml"))
    data.update(sources=sources, order=order, seed=seed, runs_dir=str(tmp_path / "runs"), **extra)
    p = tmp_path / "task.yaml"
    p.write_text(yaml.safe_dump(data))
    return p


@dataclass
class Supervisor:
    """Commands, state and events of cell ``cell_id`` over ``session``."""

    session: zenoh.Session
    cell_id: str = "cell1"
    sim_session: zenoh.Session | None = None  # the simulated cell's own keys (sim/*)
    events: list[dict[str, Any]] = field(default_factory=list)

    def __post_init__(self) -> None:
        self._sub = self.session.declare_subscriber(
            f"scoopcell/{self.cell_id}/events", lambda s: self.events.append(json.loads(s.payload.to_bytes()))
        )

    def cmd(
        self, verb: str, body: Any = None, raw: bytes | None = None, timeout_s: float = 5.0
    ) -> dict[str, Any]:
        payload = raw if raw is not None else (json.dumps(body).encode() if body is not None else b"")
        replies = list(
            self.session.get(f"scoopcell/{self.cell_id}/cmd/{verb}", payload=payload, timeout=timeout_s)
        )
        assert replies and replies[0].ok is not None, f"no reply to {verb}"
        return json.loads(replies[0].ok.payload.to_bytes())

    def state(self) -> dict[str, Any]:
        replies = list(self.session.get(f"scoopcell/{self.cell_id}/state", timeout=5.0))
        assert replies and replies[0].ok is not None, "no state reply"
        return json.loads(replies[0].ok.payload.to_bytes())

    def wait_for(
        self, pred: Callable[[dict[str, Any]], bool], timeout_s: float = 60.0, what: str = ""
    ) -> dict[str, Any]:
        deadline = time.monotonic() + timeout_s
        st = self.state()
        while not pred(st):
            if time.monotonic() > deadline:
                raise AssertionError(f"timed out waiting for {what or 'a state'}; last state {st}")
            time.sleep(0.02)
            st = self.state()
        return st

    def wait_state(self, name: str, timeout_s: float = 60.0) -> dict[str, Any]:
        return self.wait_for(lambda s: s["state"] == name, timeout_s, name)

    def _sim(self, verb: str, body: Any = None, timeout_s: float = 10.0) -> Any:
        """One query to the simulated cell's ``sim/<verb>``: its JSON reply."""
        assert self.sim_session is not None
        payload = json.dumps(body).encode() if body is not None else b""
        key = f"scoopcell/{self.cell_id}/sim/{verb}"
        replies = list(self.sim_session.get(key, payload=payload, timeout=timeout_s))
        assert replies and replies[0].ok is not None, f"no reply on sim/{verb}"
        return json.loads(replies[0].ok.payload.to_bytes())

    def sim_fault(self, device: str, fault: str) -> dict[str, Any]:
        return self._sim("fault", {"device": device, "fault": fault})

    def sim_items(self) -> list[dict[str, Any]]:
        return self._sim("items")["items"]

    def restock(self, sources: dict[str, Any], seed: int = 0) -> dict[str, Any]:
        """Clear the simulated tray and pans and fill the pans anew (``sim/restock``)."""
        return self._sim("restock", {"sources": sources, "seed": seed}, 20.0)

    def close(self) -> None:
        self._sub.undeclare()


def peer(listen: int | None = None, connect: list[int] | None = None) -> zenoh.Session:
    return zenoh.open(
        make_zenoh_config(
            ZenohSettings(
                listen=[f"tcp/127.0.0.1:{listen or 0}"],
                connect=[f"tcp/127.0.0.1:{p}" for p in (connect or [])],
            )
        )
    )


@dataclass
class InProcessCell:
    """A sim cell, its service and a supervisor, each on its own zenoh session."""

    resolved: ResolvedTask
    sim: SimCell
    served: ServedSimCell
    service: CellService
    sup: Supervisor

    def placed(self) -> dict[str, int]:
        """Items per container, judged by the physics."""
        out: dict[str, int] = {}
        for i in self.sup.sim_items():
            out[i["where"]] = out.get(i["where"], 0) + 1
        return out

    def arm_still(self, wall_s: float = 0.3, tol_rad: float = 1e-3, stopping_s: float = 0.2) -> bool:
        """After ``stopping_s`` (a stop takes its braking time), no arm motion runs and the
        joints stay put for ``wall_s`` (the world may still step: a gripper that keeps
        holding settles its scoops)."""
        time.sleep(stopping_s)
        q0 = self.sim.arm.joint_state().q_rad
        time.sleep(wall_s)
        q1 = self.sim.arm.joint_state().q_rad
        return not self.sim.arm.moving and float(abs(q1 - q0).max()) < tol_rad


@contextmanager
def in_process_cell(task_path: Path, **task_overrides: Any) -> Iterator[InProcessCell]:
    resolved = load_task(task_path)
    if task_overrides:
        resolved = replace(resolved, task=resolved.task.model_copy(update=task_overrides))
    cell = resolved.cell
    sim = build_sim_cell(cell, resolved.items, seed=resolved.task.seed)
    spawned = []
    for got in fill_sources(
        sim.world, resolved.task.sources, cell, np.random.default_rng(resolved.task.seed)
    ).values():
        spawned += got
    p_sim, p_ctl = free_port(), free_port()
    s_sim = peer(p_sim)
    served = serve_sim_cell(s_sim, cell.cell_id, sim, state_period_s=0.05)
    served.serve_control(
        lambda: items_report(sim.world, spawned, cell),
        lambda body: restock(sim, cell, resolved.items, spawned, body),
    )
    s_ctl = peer(p_ctl, [p_sim])
    service = CellService(resolved, s_ctl, Path(resolved.task.runs_dir))
    s_sup, s_lab = peer(None, [p_ctl]), peer(None, [p_sim])
    sup = Supervisor(s_sup, cell.cell_id, s_lab)
    try:
        sup.wait_for(lambda s: all(d["present"] for d in s["devices"].values()), 20.0, "every device present")
        yield InProcessCell(resolved, sim, served, service, sup)
    finally:
        sup.close()
        service.close()
        service.wait_idle(10.0)
        served.close()
        for s in (s_lab, s_sup, s_ctl, s_sim):
            s.close()
        sim.close()


def scoopcell(*args: str, log: Path) -> subprocess.Popen[bytes]:
    """Start ``scoopcell ARGS`` from the project root, its output into ``log``."""
    with log.open("wb") as f:  # the child keeps its own descriptor
        return subprocess.Popen(
            [sys.executable, "-m", "scoopcell.app.cli", *args], cwd=ROOT, stdout=f, stderr=subprocess.STDOUT
        )


def wait_for_text(log: Path, text: str, timeout_s: float = 60.0) -> None:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if log.exists() and text in log.read_text(errors="replace"):
            return
        time.sleep(0.05)
    raise AssertionError(f"{text!r} never appeared in {log}:\n{log.read_text(errors='replace')[-3000:]}")


def stop(proc: subprocess.Popen[bytes]) -> None:
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(5)


def start_service(
    tmp: Path,
    task: Path,
    p_sim: int,
    p_srv: int,
    serve_args: tuple[str, ...] = (),
    log_name: str = "serve.log",
    cell_id: str | None = None,
) -> subprocess.Popen[bytes]:
    """``scoopcell serve TASK`` on ``p_srv`` connected to the sim on ``p_sim`` (as ``cell_id``
    when given, else the cell file's, ``cell1`` in the tests' files), waited for (its log in
    ``tmp/log_name``)."""
    log = tmp / log_name
    ident = ("--cell-id", cell_id) if cell_id else ()
    proc = scoopcell(
        "serve",
        str(task),
        "--listen",
        f"tcp/127.0.0.1:{p_srv}",
        "--connect",
        f"tcp/127.0.0.1:{p_sim}",
        *ident,
        *serve_args,
        log=log,
    )
    try:
        wait_for_text(log, f"commands on scoopcell/{cell_id or 'cell1'}/cmd/*")
    except BaseException:
        stop(proc)
        raise
    return proc


def start_sim_and_service(
    tmp: Path,
    task: Path,
    p_sim: int,
    p_srv: int,
    sim_args: tuple[str, ...] = (),
    serve_args: tuple[str, ...] = (),
    sim_target: Path | None = None,
    cell_id: str | None = None,
) -> list[subprocess.Popen[bytes]]:
    """``scoopcell sim`` of ``sim_target`` (default: the task file) listening on ``p_sim`` and
    ``scoopcell serve TASK`` on ``p_srv`` connected to it, both as ``cell_id`` when given, each
    waited for (logs in ``tmp``); the processes, sim first."""
    ident = ("--cell-id", cell_id) if cell_id else ()
    target = str(sim_target or task)
    procs = [
        scoopcell("sim", target, "--listen", f"tcp/127.0.0.1:{p_sim}", *ident, *sim_args, log=tmp / "sim.log")
    ]
    try:
        wait_for_text(tmp / "sim.log", "serving arm")
        procs.append(start_service(tmp, task, p_sim, p_srv, serve_args, cell_id=cell_id))
    except BaseException:
        for p in reversed(procs):
            stop(p)
        raise
    return procs
