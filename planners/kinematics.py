"""Arm kinematics with pinocchio: forward kinematics of the TCP and a damped-least-squares IK.

Frames: ``W`` the world, ``B`` the arm's base, ``TCP`` the tool frame of the gripper. Poses are
4x4 homogeneous matrices in metres; joint vectors are radians in the arm's joint order.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import eigenpy
import numpy as np
import pinocchio as pin

from scoopcell.planners.robot_models import ArmModel
from scoopcell.planners.specs import ArmSpec, SafetyLimits


class UnreachableError(ValueError):
    """No joint configuration within the limits reaches the requested TCP pose."""


@dataclass(frozen=True)
class IkResult:
    """A converged IK solution and how closely it reaches the target."""

    q_rad: np.ndarray
    position_error_m: float
    rotation_error_rad: float
    iterations: int


@dataclass(frozen=True)
class IkSettings:
    """Levenberg–Marquardt settings; the tolerances (0.1 mm, 1 mrad) are ten times tighter
    than the cell's 1 mm / 0.01 rad contract."""

    position_tol_m: float = 1e-4
    rotation_tol_rad: float = 1e-3
    max_iterations: int = 60
    damping: float = 1e-6
    max_step_rad: float = 1.0
    random_seeds: int = 12


class ArmKinematics:
    """Forward and inverse kinematics of an arm's TCP in the world frame.

    ``T_world_base`` places the arm's base; ``T_flange_tcp`` is the tool offset of the gripper;
    joint limits (radians) bound every IK solution.
    """

    def __init__(
        self,
        arm: ArmModel,
        T_world_base: np.ndarray,
        T_flange_tcp: np.ndarray,
        lower_rad: np.ndarray,
        upper_rad: np.ndarray,
        settings: IkSettings | None = None,
    ) -> None:
        self.arm = arm
        self.T_flange_tcp = np.asarray(T_flange_tcp, dtype=float)
        self.model = pin.buildModelFromUrdf(str(arm.urdf_path))
        self.data = self.model.createData()
        if self.model.nq != arm.dof:
            raise ValueError(f"{arm.name}: pinocchio model has nq={self.model.nq}, expected {arm.dof}")
        parent = self.model.frames[self.model.getFrameId(arm.flange_parent_link)]
        placement = parent.placement * pin.SE3(se3_from_matrix(arm.T_link_flange @ T_flange_tcp))
        self.tcp_frame = self.model.addFrame(
            pin.Frame("tcp", parent.parentJoint, placement, pin.FrameType.OP_FRAME)
        )
        self.data = self.model.createData()
        self.T_world_base = np.asarray(T_world_base, dtype=float)
        self._base = pin.SE3(se3_from_matrix(self.T_world_base))
        self._base_inv = self._base.inverse()
        self.lower_rad = np.asarray(lower_rad, dtype=float)
        self.upper_rad = np.asarray(upper_rad, dtype=float)
        self.settings = settings or IkSettings()
        self._eye6 = np.eye(6)

    @property
    def dof(self) -> int:
        """Number of joints."""
        return int(self.model.nq)

    def fk(self, q_rad: np.ndarray) -> np.ndarray:
        """T_world_tcp for joint vector ``q_rad``."""
        pin.forwardKinematics(self.model, self.data, np.asarray(q_rad, dtype=float))
        oMf = pin.updateFramePlacement(self.model, self.data, self.tcp_frame)
        return np.asarray((self._base * oMf).homogeneous)

    def within_limits(self, q_rad: np.ndarray) -> bool:
        """True when every joint is inside its limits."""
        return bool(np.all(q_rad >= self.lower_rad - 1e-9) and np.all(q_rad <= self.upper_rad + 1e-9))

    def _solve_from(self, target_base: pin.SE3, q0: np.ndarray) -> IkResult | None:
        s = self.settings
        lo, hi = self.lower_rad, self.upper_rad
        q = np.minimum(np.maximum(np.asarray(q0, dtype=float), lo), hi)
        model, data, fid = self.model, self.data, self.tcp_frame
        ptol2, rtol2 = s.position_tol_m**2, s.rotation_tol_rad**2
        eye6 = self._eye6
        jacobians, placement, log6, frame_jacobian, local = (
            pin.computeJointJacobians,
            pin.updateFramePlacement,
            pin.log6,
            pin.getFrameJacobian,
            pin.LOCAL,
        )
        for it in range(s.max_iterations):
            jacobians(model, data, q)
            err = log6(placement(model, data, fid).actInv(target_base)).vector
            pe2 = err[0] * err[0] + err[1] * err[1] + err[2] * err[2]
            re2 = err[3] * err[3] + err[4] * err[4] + err[5] * err[5]
            if pe2 < ptol2 and re2 < rtol2:
                return IkResult(q, math.sqrt(pe2), math.sqrt(re2), it)
            J = frame_jacobian(model, data, fid, local)
            JJt = J @ J.T + (s.damping + 1e-3 * (pe2 + re2)) * eye6
            dq = J.T @ eigenpy.LLT(JJt).solve(err)  # SPD: Cholesky, far cheaper than np.linalg for 6×6
            n = max(dq.max(), -dq.min())
            if n > s.max_step_rad:
                dq *= s.max_step_rad / n
            q = np.minimum(np.maximum(q + dq, lo), hi)
        return None

    def ik(
        self, T_world_tcp: np.ndarray, q_seed_rad: np.ndarray, rng: np.random.Generator | None = None
    ) -> IkResult:
        """The joint vector reaching ``T_world_tcp`` nearest to ``q_seed_rad``.

        Tries the seed first (a converged solution from it is the nearest in practice), then
        random seeds within the limits, keeping the solution nearest to the seed.
        Raises UnreachableError when none converges.
        """
        target = self._base_inv * pin.SE3(se3_from_matrix(T_world_tcp))
        seed = np.asarray(q_seed_rad, dtype=float)
        first = self._solve_from(target, seed)
        if first is not None:
            return first
        rng = rng or np.random.default_rng(0)
        best: IkResult | None = None
        for _ in range(self.settings.random_seeds):
            cand = self._solve_from(target, rng.uniform(self.lower_rad, self.upper_rad))
            if cand is not None and (
                best is None or np.linalg.norm(cand.q_rad - seed) < np.linalg.norm(best.q_rad - seed)
            ):
                best = cand
        if best is None:
            p = np.round(np.asarray(T_world_tcp)[:3, 3], 4).tolist()
            raise UnreachableError(
                f"TCP target at {p} m (world) is out of reach of the {self.arm.name} within its joint limits"
            )
        return best

    def ik_branches(
        self,
        T_world_tcp: np.ndarray,
        q_seed_rad: np.ndarray,
        rng: np.random.Generator | None = None,
        tries: int = 24,
        min_apart_rad: float = 0.2,
    ) -> list[IkResult]:
        """Distinct joint vectors reaching ``T_world_tcp`` (no two within ``min_apart_rad`` on
        every joint), nearest ``q_seed_rad`` first: the seed's own solution and those from
        ``tries`` random seeds within the limits. Empty when none converges."""
        target = self._base_inv * pin.SE3(se3_from_matrix(T_world_tcp))
        seed = np.asarray(q_seed_rad, dtype=float)
        rng = rng or np.random.default_rng(0)
        found = [self._solve_from(target, seed)]
        found += [self._solve_from(target, rng.uniform(self.lower_rad, self.upper_rad)) for _ in range(tries)]
        return _distinct([r for r in found if r is not None], seed, min_apart_rad)


def _distinct(solutions: list[IkResult], seed: np.ndarray, min_apart_rad: float) -> list[IkResult]:
    out: list[IkResult] = []
    for r in sorted(solutions, key=lambda r: float(np.linalg.norm(r.q_rad - seed))):
        if all(float(np.max(np.abs(r.q_rad - o.q_rad))) > min_apart_rad for o in out):
            out.append(r)
    return out


def se3_from_matrix(T: np.ndarray) -> pin.SE3:
    """A pinocchio SE3 from a 4x4 homogeneous matrix (rotation re-orthonormalised)."""
    T = np.asarray(T, dtype=float)
    U, _, Vt = np.linalg.svd(T[:3, :3])
    R = U @ Vt
    return pin.SE3(R, T[:3, 3].copy())


def cell_arm_kinematics(
    arm: ArmSpec, T_flange_tcp: np.ndarray, safety: SafetyLimits, model: ArmModel | None = None
) -> ArmKinematics:
    """The kinematics of a cell's arm (its model, base pose and joint limits) with a gripper's
    TCP at ``T_flange_tcp``, in the world frame."""
    from scoopcell.planners.robot_models import load_arm_model

    return ArmKinematics(
        model or load_arm_model(arm.model),
        arm.base_pose.matrix(),
        T_flange_tcp,
        np.asarray(safety.joint_lower_rad),
        np.asarray(safety.joint_upper_rad),
    )
