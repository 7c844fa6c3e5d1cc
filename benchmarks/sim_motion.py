"""Benchmark of the simulated cell and the motion planners; prints one JSON object.

- realtime_factor: simulated seconds per wall second of the single-item tray order (the
  task, palm-camera frame included) as ``scoopcell run`` runs it, through zenoh clients, median
  of several seeds; construction of the world excluded. realtime_factor_direct_backends: the
  same with the skill calling the sim backends directly (physics and planning alone).
- ik_us_pinocchio / ik_us_pybullet: median time of our pinocchio IK and of pybullet's
  calculateInverseKinematics on the same 100 TCP targets (FK of home ± U(1 rad) per joint),
  both started from the home configuration; ik_success_*: the share within 1 mm and 0.01 rad.
- trajectory_us: median ruckig time of a 6-DoF point-to-point move between random configurations.

Usage: .venv/bin/python benchmarks/sim_motion.py [--seeds N]
"""

from __future__ import annotations

import argparse
import json
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from scipy.spatial.transform import Rotation

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT))

from scoopcell.app.tray.run import run_tray_task  # noqa: E402
from scoopcell.app.tray.task import load_task  # noqa: E402
from scoopcell.planners.trajectory import MotionLimits, plan_joint_move  # noqa: E402
from scoopcell.sim_cell.tray.cell import build_sim_cell  # noqa: E402

TASK = ROOT / "config" / "tasks" / "single_pick.yaml"


def realtime(
    seeds: int,
    resolution: tuple[int, int] | None = None,
    via_zenoh: bool = True,
    spread: list[float] | None = None,
) -> tuple[float, int]:
    factors, ok = [], 0
    with tempfile.TemporaryDirectory() as d:
        for seed in range(1, seeds + 1):
            resolved = load_task(TASK, overrides={"seed": seed})
            s = run_tray_task(
                resolved,
                Path(d),
                printer=lambda line: None,
                camera_resolution=resolution,
                via_zenoh=via_zenoh,
            )
            factors.append(s.realtime_factor)
            ok += int(s.success)
    if spread is not None:
        spread[:] = [min(factors), max(factors)]
    return statistics.median(factors), ok


def _err(T_a: np.ndarray, T_b: np.ndarray) -> tuple[float, float]:
    dp = float(np.linalg.norm(T_a[:3, 3] - T_b[:3, 3]))
    dr = float((Rotation.from_matrix(T_a[:3, :3]).inv() * Rotation.from_matrix(T_b[:3, :3])).magnitude())
    return dp, dr


def ik_comparison(n: int = 100) -> dict[str, float]:
    resolved = load_task(TASK)
    with tempfile.TemporaryDirectory() as d:
        sim = build_sim_cell(resolved.cell, resolved.items, cache_dir=Path(d))
        try:
            kin = sim.kinematics
            bc, robot = sim.world.bc, sim.world.robot
            joints = list(sim.world.idx.arm_joints)
            home = np.asarray(resolved.cell.arm.home_q_rad)
            rng = np.random.default_rng(42)
            lo, hi = kin.lower_rad, kin.upper_rad
            targets = [kin.fk(np.clip(home + rng.uniform(-1.0, 1.0, kin.dof), lo, hi)) for _ in range(n)]
            n_movable = bc.getNumJoints(robot)
            movable = [j for j in range(n_movable) if bc.getJointInfo(robot, j)[2] != bc.JOINT_FIXED]
            arm_cols = [movable.index(j) for j in joints]
            t_pin, t_pb, ok_pin, ok_pb = [], [], 0, 0
            for T in targets:
                t0 = time.perf_counter()
                try:
                    q = kin.ik(T, home).q_rad
                    good = True
                except ValueError:
                    good = False
                t_pin.append(time.perf_counter() - t0)
                if good:
                    dp, dr = _err(kin.fk(q), T)
                    ok_pin += int(dp < 1e-3 and dr < 1e-2)
                for j, qi in zip(joints, home, strict=True):
                    bc.resetJointState(robot, j, float(qi))
                # pybullet wants the TCP link's world pose.
                pos = T[:3, 3].tolist()
                orn = Rotation.from_matrix(T[:3, :3]).as_quat().tolist()
                t0 = time.perf_counter()
                sol = bc.calculateInverseKinematics(
                    robot,
                    sim.world.idx.tcp_link,
                    pos,
                    orn,
                    lowerLimits=[-np.pi] * len(movable),
                    upperLimits=[np.pi] * len(movable),
                    jointRanges=[2 * np.pi] * len(movable),
                    restPoses=[0.0] * len(movable),
                )
                t_pb.append(time.perf_counter() - t0)
                qpb = np.asarray(sol)[arm_cols]
                dp, dr = _err(kin.fk(qpb), T)
                ok_pb += int(dp < 1e-3 and dr < 1e-2)
        finally:
            sim.close()
    return {
        "ik_us_pinocchio": round(statistics.median(t_pin) * 1e6, 1),
        "ik_us_pybullet": round(statistics.median(t_pb) * 1e6, 1),
        "ik_success_pinocchio": ok_pin / n,
        "ik_success_pybullet": ok_pb / n,
    }


def trajectory_us(n: int = 200) -> float:
    resolved = load_task(TASK)
    limits = MotionLimits.from_safety(resolved.cell.safety)
    rng = np.random.default_rng(1)
    times = []
    for _ in range(n):
        q0, q1 = rng.uniform(-2.5, 2.5, 6), rng.uniform(-2.5, 2.5, 6)
        t0 = time.perf_counter()
        plan_joint_move(q0, q1, limits)
        times.append(time.perf_counter() - t0)
    return round(statistics.median(times) * 1e6, 1)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=9, help="scripted runs for the real-time factor")
    args = ap.parse_args()
    resolved = load_task(TASK)
    cam = resolved.cell.camera
    spread: list[float] = []
    rtf, ok = realtime(args.seeds, spread=spread)
    rtf_direct, _ = realtime(args.seeds, via_zenoh=False)
    rtf_640, _ = realtime(max(args.seeds // 2, 1), (640, 512))
    out = {
        "realtime_factor": rtf,
        "realtime_factor_min_max": spread,
        "realtime_factor_direct_backends": rtf_direct,
        "realtime_camera_px": [cam.width_px, cam.height_px],
        "realtime_factor_camera_640x512": rtf_640,
        "single_pick_success": f"{ok}/{args.seeds}",
        **ik_comparison(),
        "trajectory_us": trajectory_us(),
    }
    print(json.dumps(out))


if __name__ == "__main__":
    main()
