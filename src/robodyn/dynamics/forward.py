"""Forward dynamics: the accelerations q̈ that torques τ produce.

Solves M q̈ = τ − C q̇ − g − Jᵀ F_ext − τ_f. Uncoupled robots use Pinocchio's ABA; robots
with mimic joints (which ABA refuses) solve the projected system Gᵀ M G q̈ = τ − Gᵀ h by
a Cholesky factorisation, as does the hand calculation. M⁻¹ is never formed. A mass
matrix that is singular is a model error naming the joints that move no mass.
"""

from __future__ import annotations

import numpy as np

from robodyn.dynamics.terms import friction_torques, symmetric
from robodyn.dynamics.wrench import Wrench, wrench_torques
from robodyn.errors import InputError, ModelError
from robodyn.model import RobotModel


def forward_dynamics(
    robot: RobotModel,
    positions: np.ndarray,
    velocities: np.ndarray,
    torques: np.ndarray,
    *,
    wrench: Wrench | None = None,
    friction: bool = True,
    validate: bool = True,
) -> np.ndarray:
    """q̈ from τ [rad/s²] or [m/s²].

    Args:
        robot: the model.
        positions, velocities: the state, SI per joint.
        torques: applied joint torques [N·m] or [N].
        wrench: a wrench the robot exerts at a frame, or None.
        friction: whether the URDF's damping and Coulomb friction act (sign(0) = 0).
        validate: factor M to refuse a singular model (False in simulation loops,
            where the result is checked for finiteness only).

    Raises:
        ModelError: M(q) is singular (massless joints), or the result is not finite.
    """
    import pinocchio as pin

    model, data = robot.model, robot.data
    q = robot.configuration(positions)
    v = np.asarray(velocities, dtype=float)
    effective = np.asarray(torques, dtype=float).copy()
    if wrench is not None:
        effective -= wrench_torques(robot, positions, wrench)
    if friction:
        effective -= friction_torques(robot, v)
    v_full = robot.expand(v)
    if robot.coupled:
        M = robot.reduce_matrix(symmetric(pin.crba(model, data, q)))
        bias = robot.reduce(np.array(pin.nonLinearEffects(model, data, q, v_full)))
        return cholesky_solve(M, effective - bias, robot.names, robot.description.path)
    if validate:
        M = robot.reduce_matrix(symmetric(pin.crba(model, data, q)))
        cholesky(M, robot.names, robot.description.path)
    tau_full = robot.expand(effective)
    qdd = robot.reduce(np.array(pin.aba(model, data, q, v_full, tau_full)))
    if not np.isfinite(qdd).all():
        raise ModelError(f"{robot.description.path}: q̈ is not finite: the mass matrix is "
                         "singular or the inputs overflow")
    return qdd


def singular_joints(M: np.ndarray, names: list[str]) -> list[str]:
    """The joints a (nearly) singular M leaves without mass: a zero diagonal, else the
    joints of the eigenvector of the smallest eigenvalue."""
    diagonal = np.abs(np.diag(M))
    scale = max(float(diagonal.max(initial=0.0)), 1e-300)
    empty = [name for name, d in zip(names, diagonal, strict=True) if d <= 1e-12 * scale]
    if empty:
        return empty
    _, vectors = np.linalg.eigh(M)
    weights = np.abs(vectors[:, 0])
    return [name for name, w in zip(names, weights, strict=True) if w >= 0.3 * weights.max()]


def cholesky(M: np.ndarray, names: list[str], path: str) -> np.ndarray:
    """The Cholesky factor L of M (M = L Lᵀ).

    Raises:
        ModelError: M is not finite or not positive definite; names the joints.
    """
    if not np.isfinite(M).all():
        raise ModelError(f"{path}: the mass matrix is not finite: masses, inertias or "
                         "lengths overflow")
    try:
        L = np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        L = None
    if L is None or np.diag(L).min() <= 1e-9 * np.sqrt(np.abs(np.diag(M)).max()):
        joints = singular_joints(M, names)
        raise ModelError(
            f"{path}: the mass matrix is singular: joint{'s' * (len(joints) > 1)} "
            f"{', '.join(joints)} move{'s' * (len(joints) == 1)} no mass or inertia, so no "
            "acceleration follows from the torques",
            "give the links below them mass and inertia (robodyn check lists them)")
    return L


def cholesky_solve(M: np.ndarray, rhs: np.ndarray, names: list[str], path: str) -> np.ndarray:
    """x of M x = rhs through the Cholesky factor (M⁻¹ is never formed)."""
    L = cholesky(M, names, path)
    x = np.linalg.solve(L.T, np.linalg.solve(L, rhs))
    if not np.isfinite(x).all():
        raise ModelError(f"{path}: q̈ is not finite: the inputs overflow")
    return x


def solve_forward(
    mass_matrix: np.ndarray,
    bias: np.ndarray,
    gravity: np.ndarray,
    torques: np.ndarray,
    external: np.ndarray | None = None,
) -> np.ndarray:
    """q̈ of M q̈ = τ − c − g − τ_ext for numbers given by hand, by a Cholesky solve.

    Args:
        mass_matrix: M, symmetric positive definite.
        bias: c = C q̇; gravity: g; torques: τ; external: τ_ext = Jᵀ F_ext or None.

    Raises:
        InputError: shapes that do not match, or an M that is not symmetric positive
            definite.
    """
    M = np.asarray(mass_matrix, dtype=float)
    n = M.shape[0]
    vectors = {"--bias": bias, "--gravity-torque": gravity, "--tau": torques}
    if external is not None:
        vectors["--external-torque"] = external
    if M.shape != (n, n):
        raise InputError(f"--mass-matrix: expected a square matrix, got {M.shape[0]}×{M.shape[1]}")
    for option, vector in vectors.items():
        if np.shape(vector) != (n,):
            raise InputError(f"{option}: expected {n} values to match the {n}×{n} mass matrix, "
                             f"got {np.size(vector)}")
    if not np.allclose(M, M.T, rtol=1e-12, atol=1e-12 * np.abs(M).max()):
        raise InputError("--mass-matrix: not symmetric", "a mass matrix equals its transpose")
    try:
        L = np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        raise InputError("--mass-matrix: not positive definite",
                         "a mass matrix has only positive eigenvalues") from None
    rhs = np.asarray(torques) - np.asarray(bias) - np.asarray(gravity)
    if external is not None:
        rhs = rhs - np.asarray(external)
    result = np.linalg.solve(L.T, np.linalg.solve(L, rhs))
    if not np.isfinite(result).all():
        raise InputError("the hand calculation overflows: q̈ is not finite")
    return result
