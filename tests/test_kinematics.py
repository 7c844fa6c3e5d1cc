"""Pinocchio IK round trips for both arms, limits respected, unreachable targets refused."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from scoopcell.planners.kinematics import ArmKinematics, UnreachableError
from scoopcell.planners.robot_models import load_arm_model
from scoopcell.planners.tray.cell_spec import CellSpec


def _kin(arm: str, cell: CellSpec) -> ArmKinematics:
    model = load_arm_model(arm)
    lim = np.pi if arm == "ur5" else None
    if lim is not None:
        lower, upper = -lim * np.ones(6), lim * np.ones(6)
    else:
        import pinocchio as pin

        m = pin.buildModelFromUrdf(str(model.urdf_path))
        lower, upper = m.lowerPositionLimit.copy(), m.upperPositionLimit.copy()
    return ArmKinematics(model, np.eye(4), cell.gripper.T_flange_tcp(), lower, upper)


def _pose_error(T_a: np.ndarray, T_b: np.ndarray) -> tuple[float, float]:
    dp = float(np.linalg.norm(T_a[:3, 3] - T_b[:3, 3]))
    dr = float((Rotation.from_matrix(T_a[:3, :3]).inv() * Rotation.from_matrix(T_b[:3, :3])).magnitude())
    return dp, dr


@pytest.mark.parametrize("arm", ["ur5", "iiwa7"])
def test_ik_round_trip_within_1mm_and_10mrad(arm: str, cell: CellSpec) -> None:
    kin = _kin(arm, cell)
    rng = np.random.default_rng(7)
    solved = 0
    for _ in range(40):
        q_true = rng.uniform(kin.lower_rad * 0.9, kin.upper_rad * 0.9)
        target = kin.fk(q_true)
        seed = np.clip(q_true + rng.normal(0.0, 0.4, kin.dof), kin.lower_rad, kin.upper_rad)
        res = kin.ik(target, seed, rng)
        dp, dr = _pose_error(kin.fk(res.q_rad), target)
        assert dp < 1e-3 and dr < 1e-2
        assert kin.within_limits(res.q_rad)
        solved += 1
    assert solved == 40


def test_ik_prefers_the_solution_nearest_the_current_joints(cell: CellSpec) -> None:
    kin = _kin("ur5", cell)
    q_now = np.array([0.0, -1.3, 1.3, -1.57, -1.57, 0.0])
    target = kin.fk(q_now)
    target[2, 3] -= 0.05  # 5 cm lower: the nearest solution is a small change
    res = kin.ik(target, q_now)
    assert np.max(np.abs(res.q_rad - q_now)) < 0.3


def test_ik_branches_are_distinct_solutions_nearest_first(cell: CellSpec) -> None:
    """A UR5 pose has several elbow and wrist branches: each one found reaches the pose, no two
    are the same, and the seed's own comes first (a joint move that the nearest branch's sweep
    makes collide can take another)."""
    kin = _kin("ur5", cell)
    q_now = np.array([0.3, -1.2, 1.4, -1.8, -1.57, 0.2])
    target = kin.fk(q_now)
    branches = kin.ik_branches(target, q_now, np.random.default_rng(3))
    assert len(branches) >= 2
    assert np.max(np.abs(branches[0].q_rad - q_now)) < 1e-3
    dists = [float(np.linalg.norm(b.q_rad - q_now)) for b in branches]
    assert dists == sorted(dists)
    for i, a in enumerate(branches):
        dp, dr = _pose_error(kin.fk(a.q_rad), target)
        assert dp < 1e-3 and dr < 1e-2
        for b in branches[i + 1 :]:
            assert np.max(np.abs(a.q_rad - b.q_rad)) > 0.2


def test_ik_refuses_an_unreachable_target(cell: CellSpec) -> None:
    kin = _kin("ur5", cell)
    T = np.eye(4)
    T[:3, 3] = [2.0, 0.0, 0.5]  # 2 m away: beyond the UR5's 0.85 m reach
    with pytest.raises(UnreachableError, match="out of reach"):
        kin.ik(T, np.zeros(6))


def test_ik_respects_tight_joint_limits(cell: CellSpec) -> None:
    model = load_arm_model("ur5")
    lower = np.array([-0.2, -2.0, 0.5, -2.5, -2.0, -0.5])
    upper = np.array([0.2, -0.8, 2.0, -0.8, -1.0, 0.5])
    kin = ArmKinematics(model, np.eye(4), cell.gripper.T_flange_tcp(), lower, upper)
    q_in = np.array([0.1, -1.3, 1.3, -1.57, -1.57, 0.2])
    res = kin.ik(kin.fk(q_in), (lower + upper) / 2)
    assert np.all(res.q_rad >= lower - 1e-9) and np.all(res.q_rad <= upper + 1e-9)
    # The same pose with the base turned by 1 rad is outside the shoulder's ±0.2 rad.
    q_out = q_in.copy()
    q_out[0] = 1.0
    with pytest.raises(UnreachableError):
        kin.ik(kin.fk(q_out), (lower + upper) / 2)
