"""Device nodes and clients over zenoh on loopback: calls, typed errors, stop, presence loss,
and a few hundred malformed requests that must neither crash the node nor move anything."""

from __future__ import annotations

import json
import subprocess
import sys
import threading
import time
from collections.abc import Iterator

import numpy as np
import pytest
import zenoh

from scoopcell.app.tray.sim_service import CellClients, ServedSimCell, connect_cell, serve_sim_cell
from scoopcell.behaviors.top_down import T_world_tcp_down
from scoopcell.devices.errors import BadRequest, DeviceLost, MotionRejected
from scoopcell.devices.zenoh_client import ArmClient
from scoopcell.sim_cell.tray.cell import SimCell
from tests.conftest import ROOT
from tests.peers.zenoh_helpers import connecting_session, free_port, listening_session


@pytest.fixture()
def served(sim: SimCell) -> Iterator[tuple[ServedSimCell, CellClients, zenoh.Session]]:
    port = free_port()
    node_session = listening_session(port)
    client_session = connecting_session(port)
    srv = serve_sim_cell(node_session, "t1", sim, state_period_s=0.02)
    clients = connect_cell(client_session, "t1", timeout_s=10.0)
    yield srv, clients, client_session
    clients.disconnect()
    srv.close()
    client_session.close()
    node_session.close()


def test_arm_and_gripper_move_through_zenoh(served, cell) -> None:
    srv, c, _ = served
    x, y, z = cell.container("bin_table").pose.xyz_m
    target = T_world_tcp_down((x, y, z + 0.12), 0.0)
    r = c.arm.move_to_pose(target)
    assert r.status == "done"
    assert np.allclose(c.arm.tcp_pose()[:3, 3], target[:3, 3], atol=2e-3)
    s = c.gripper.open(0.08)
    assert s.opening_m == pytest.approx(0.08, abs=0.005)
    f = c.camera.read()
    assert f.image_bgr.shape == (cell.camera.height_px, cell.camera.width_px, 3)
    assert f.intrinsics.fx_px == pytest.approx(srv.sim.camera.intrinsics().fx_px)
    assert c.ft.wrench().force_n.shape == (3,)


def test_back_to_back_motions_never_find_the_device_busy(served) -> None:
    """The motion slot is freed before the reply goes out: a client that sends its next motion
    the moment one is answered (as every skill does) is never refused as busy. (The race this
    guards showed on a loaded machine, where tray runs failed now and then with DeviceBusy.)"""
    _, clients, _ = served
    clients.gripper.open(0.05)
    for _ in range(400):
        clients.gripper.open(0.05)  # already there: answered within microseconds of the call
    # (raised DeviceBusy now and then when the slot was freed only after the reply)


def test_state_is_published_with_sequence_numbers(served) -> None:
    _, c, _ = served
    got: list[dict] = []
    sub = c.arm.subscribe_state(got.append)
    deadline = time.monotonic() + 5.0
    while len(got) < 5 and time.monotonic() < deadline:
        time.sleep(0.02)
    sub.undeclare()
    assert len(got) >= 5
    seqs = [m["seq"] for m in got]
    assert seqs == sorted(seqs) and len(set(seqs)) == len(seqs)
    assert len(got[-1]["state"]["q_rad"]) == 6 and "stamp_s" in got[-1]


def test_typed_errors_reach_the_caller(served) -> None:
    _, c, _ = served
    far = T_world_tcp_down((2.0, 0.0, 0.3), 0.0)
    with pytest.raises(MotionRejected, match="workspace"):
        c.arm.move_linear(far)
    with pytest.raises(BadRequest, match="speed_scale"):
        c.arm.move_joints(np.zeros(6), speed_scale=3.0)


def test_stop_from_another_thread_cancels_a_long_move(served) -> None:
    _, c, _ = served
    q0 = c.arm.joint_state().q_rad
    out: list = []
    t = threading.Thread(
        target=lambda: out.append(c.arm.move_joints(q0 + np.array([-1.5, 0, 0, 0, 0, 0]), 0.01))
    )
    t.start()
    time.sleep(0.3)
    t_stop = time.monotonic()
    c.arm.stop()
    t.join(10.0)
    assert out and out[0].status == "stopped"
    assert time.monotonic() - t_stop < 0.5
    # The sim honoured it within one control period of simulated time.
    assert abs(out[0].q_rad[0] - q0[0]) < 1.4


def _garbage_requests(dof: int) -> list[tuple[str, bytes]]:
    lim = 3.2
    bad_args = [
        {"q_rad": [0.0] * dof, "speed_scale": 0.0},
        {"q_rad": [0.0] * dof, "speed_scale": -1},
        {"q_rad": [0.0] * dof, "speed_scale": "fast"},
        {"q_rad": "zero"},
        {"q_rad": [lim * 2] * dof},
        {"q_rad": [1e308] * dof},
        {"q_rad": [float("nan")] * dof},
        {"q_rad": [0.0] * 50},
        {"q_rad": [0.0] * dof, "extra": 1},
        {},
        {"T_world_tcp": [[1, 0], [0, 1]]},
        {"T_world_tcp": (np.eye(4) * 2).tolist()},
    ]
    out: list[tuple[str, bytes]] = []
    for verb in ("move_joints", "move_to_pose", "move_linear", "guarded_move_linear"):
        for a in bad_args:
            out.append((verb, json.dumps({"args": a}).encode()))
    rng = np.random.default_rng(0)
    for i in range(120):
        out.append(("move_joints", bytes(rng.integers(0, 256, int(rng.integers(1, 200))).astype(np.uint8))))
        out.append((f"no_such_verb_{i}", b"{}"))
    out += [("move_joints", b"[1,2,3]"), ("move_joints", b'{"args": 5}'), ("move_joints", b'{"argz": {}}')]
    out += [("move_joints", b"{" * 5000), ("move_joints", b'{"args": {"q_rad": [' + b"1," * 40000 + b"1]}}")]
    out += [
        (
            "guarded_move_linear",
            json.dumps({"args": {"T_world_tcp": np.eye(4).tolist(), "force_threshold_n": -5}}).encode(),
        )
    ]
    return out


def test_hundreds_of_malformed_requests_are_refused_and_nothing_moves(served) -> None:
    srv, c, session = served
    q_before = srv.sim.arm.joint_state().q_rad
    t_before = srv.sim.world.time_s
    requests = _garbage_requests(6)
    assert len(requests) > 250
    for verb, payload in requests:
        replies = list(session.get(f"{c.arm.prefix}/rpc/{verb}", payload=payload, timeout=3.0))
        assert len(replies) == 1 and replies[0].ok is not None, verb
        msg = json.loads(replies[0].ok.payload.to_bytes())
        assert msg["ok"] is False and msg["error"]["message"], (verb, payload[:60])
    # A joint target beyond the configured limits is refused by the backend, not moved.
    with pytest.raises(MotionRejected, match="outside"):
        c.arm.move_joints(np.array([0.0, 0.0, 3.5, 0.0, 0.0, 0.0]))
    assert srv.sim.world.time_s == t_before  # no physics step: nothing moved
    np.testing.assert_allclose(srv.sim.arm.joint_state().q_rad, q_before, atol=1e-9)
    assert c.arm.call("ping")["kind"] == "arm"  # the node lives on


def test_client_raises_device_lost_when_the_node_is_killed_mid_call() -> None:
    port = free_port()
    cmd = [sys.executable, "-m", "tests.peers.slow_arm_node", str(port), "lost1"]
    proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
    session = connecting_session(port)
    try:
        assert proc.stdout is not None and proc.stdout.readline().strip() == "ready"
        arm = ArmClient(session, "lost1", "arm", call_timeout_s=2.0)
        assert arm.wait_alive(10.0)
        errors: list[BaseException] = []
        done_at: list[float] = []

        def call() -> None:
            try:
                arm.move_joints(np.zeros(6))
            except BaseException as e:
                errors.append(e)
            done_at.append(time.monotonic())

        t = threading.Thread(target=call)
        t.start()
        time.sleep(0.5)
        killed_at = time.monotonic()
        proc.kill()
        t.join(5.0)
        assert errors and isinstance(errors[0], DeviceLost)
        assert done_at[0] - killed_at < 1.5  # within the configured 1 s (+ margin)
        with pytest.raises(DeviceLost):
            arm.joint_state()
        # The device comes back: the client recovers.
        proc.wait()
        assert proc.stdout is not None
        proc.stdout.close()
        proc = subprocess.Popen(cmd, cwd=ROOT, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL, text=True)
        assert proc.stdout is not None and proc.stdout.readline().strip() == "ready"
        assert arm.wait_alive(10.0)
        assert arm.call("ping")["name"] == "arm"
        arm.disconnect()
    finally:
        proc.kill()
        proc.wait()
        if proc.stdout is not None:
            proc.stdout.close()
        session.close()


def test_camera_stream_publishes_jpeg_frames_while_subscribed(sim: SimCell) -> None:
    port = free_port()
    node_s, client_s = listening_session(port), connecting_session(port)
    srv = serve_sim_cell(node_s, "cam1", sim, state_period_s=None, frame_period_s=0.05)
    try:
        cam = connect_cell(client_s, "cam1").camera
        frames = []
        sub = cam.subscribe(frames.append)
        deadline = time.monotonic() + 10
        while len(frames) < 3 and time.monotonic() < deadline:
            time.sleep(0.02)
        sub.undeclare()
        assert len(frames) >= 3
        assert frames[-1].seq > frames[0].seq and frames[-1].intrinsics.width_px == sim.camera.spec.width_px
    finally:
        srv.close()
        client_s.close()
        node_s.close()


def test_the_arm_node_refuses_targets_beyond_the_cells_limits_whoever_sends_them(served, cell) -> None:
    """Limits at the device: a call straight to ``dev/arm/rpc/*`` (no planner in between) with a
    target outside the workspace box, or too fast, is refused with the reason; nothing moves."""
    srv, clients, _ = served
    sim = srv.sim
    t0, q0 = sim.world.time_s, sim.arm.joint_state().q_rad.copy()
    lo, hi = np.asarray(cell.safety.workspace_min_m), np.asarray(cell.safety.workspace_max_m)
    # a joint target within the joint limits whose TCP is outside the box (below the table)
    rng = np.random.default_rng(3)
    lower, upper = np.asarray(cell.safety.joint_lower_rad), np.asarray(cell.safety.joint_upper_rad)
    q_out = next(
        q
        for q in (rng.uniform(np.maximum(lower, -3.0), np.minimum(upper, 3.0)) for _ in range(2000))
        if sim.arm.kin.fk(q)[2, 3] < lo[2] - 0.05
    )
    T_out = T_world_tcp_down((0.4, 0.0, lo[2] - 0.2))
    T_in = T_world_tcp_down((0.4, 0.0, 0.3))
    refusals = {
        "move_joints below the table": lambda: clients.arm.move_joints(q_out),
        "move_linear below the table": lambda: clients.arm.move_linear(T_out),
        "move_to_pose beyond the box": lambda: clients.arm.move_to_pose(
            T_world_tcp_down((hi[0] + 0.3, 0.0, 0.3))
        ),
        "guarded move below the table": lambda: clients.arm.guarded_move_linear(T_out, 5.0),
        "move_linear too fast": lambda: clients.arm.move_linear(T_in, speed_m_s=2.0),
    }
    for what, call in refusals.items():
        with pytest.raises(MotionRejected, match=r"workspace box|TCP speed") as e:
            call()
        assert "m" in str(e.value), what
    assert sim.world.time_s == t0  # not one physics step
    assert np.array_equal(sim.arm.joint_state().q_rad, q0)
    # within the limits the same node moves
    assert clients.arm.move_linear(T_in, speed_m_s=0.3).status == "done"


def test_the_gripper_node_refuses_an_effort_above_the_cells_maximum(cell, items, tmp_path) -> None:
    from scoopcell.sim_cell.tray.cell import build_sim_cell

    gentle = cell.model_copy(update={"gripper": cell.gripper.model_copy(update={"max_close_effort": 0.5})})
    sim = build_sim_cell(gentle, items, seed=0, cache_dir=tmp_path / "models")
    port = free_port()
    node_s, client_s = listening_session(port), connecting_session(port)
    srv = serve_sim_cell(node_s, "g1", sim, state_period_s=None)
    clients = connect_cell(client_s, "g1", timeout_s=10.0)
    try:
        t0 = sim.world.time_s
        with pytest.raises(MotionRejected, match=r"effort 0\.8 is outside \(0, 0\.5\]"):
            clients.gripper.close(0.8)
        assert sim.world.time_s == t0  # refused before anything moved
        assert clients.gripper.close(0.5).opening_m >= 0.0  # within the limit it closes
    finally:
        clients.disconnect()
        srv.close()
        client_s.close()
        node_s.close()
        sim.close()
