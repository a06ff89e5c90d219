"""Forward dynamics: the accelerations q̈ that torques τ produce.

Solves M q̈ = τ − C q̇ − g − Jᵀ F_ext − τ_f. Uncoupled robots use Pinocchio's ABA; robots
with mimic joints (which ABA refuses) solve the projected system Gᵀ M G q̈ = τ − Gᵀ h by
a Cholesky factorisation, as does the hand calculation. M⁻¹ is never formed. A mass
matrix that is singular is a model error naming the joints that move no mass. A
floating base is unactuated; with contacts, Pinocchio's constraintDynamics gives q̈ and
the contact forces.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from robodyn.dynamics.base import BaseState, full_velocity, world_acceleration
from robodyn.dynamics.base import configuration as base_configuration
from robodyn.dynamics.contacts import Contact, constrained_forward
from robodyn.dynamics.terms import friction_forces
from robodyn.dynamics.wrench import Wrench, wrench_forces
from robodyn.errors import InputError, ModelError
from robodyn.model import RobotModel, symmetric


@dataclass(frozen=True)
class Motion:
    """The outcome of forward dynamics.

    Attributes:
        qdd: the user's joints' accelerations [rad/s²] or [m/s²].
        base_acceleration: a floating base's p̈ [m/s²] and ω̇ [rad/s²], world axes, or None.
        contact_forces: the forces the contacts apply to the robot (world axes), one row
            per contact (3 or 6 values), or [].
        redundant: whether the contacts over-determine the motion (forces: minimum norm).
    """

    qdd: np.ndarray
    base_acceleration: np.ndarray | None = None
    contact_forces: list[np.ndarray] = field(default_factory=list)
    redundant: bool = False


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
    """q̈ from τ [rad/s²] or [m/s²] (a floating base at rest at the origin, no contacts).

    See `forward_motion` for the arguments and errors.
    """
    return forward_motion(robot, positions, velocities, torques, wrench=wrench,
                          friction=friction, validate=validate).qdd


def forward_motion(
    robot: RobotModel,
    positions: np.ndarray,
    velocities: np.ndarray,
    torques: np.ndarray,
    *,
    wrench: Wrench | None = None,
    friction: bool = True,
    validate: bool = True,
    base: BaseState | None = None,
    contacts: list[Contact] | None = None,
) -> Motion:
    """The accelerations that torques τ produce, and the contact forces.

    Args:
        robot: the model.
        positions, velocities: the state, SI per joint.
        torques: applied joint torques [N·m] or [N] (a floating base is unactuated).
        wrench: a wrench the robot exerts at a frame, or None.
        friction: whether the URDF's damping and Coulomb friction act (sign(0) = 0).
        validate: factor M to refuse a singular model (False in simulation loops,
            where the result is checked for finiteness only).
        base: a floating base's pose and twist (world axes); None: at rest at the origin.
        contacts: frames held still by the environment (Pinocchio's constraintDynamics).

    Raises:
        ModelError: M(q) is singular (massless joints), or the result is not finite.
    """
    model, data = robot.model, robot.data
    state = base if base is not None or not robot.floating else BaseState.at_rest()
    q = base_configuration(robot, positions, state)
    v_full = full_velocity(robot, state, np.asarray(velocities, dtype=float))
    passive = np.zeros(model.nv)  # what acts besides the joint torques, as generalized forces
    if wrench is not None:
        passive += wrench_forces(robot, q, wrench)
    if friction:
        passive += friction_forces(robot, v_full)
    tau = np.asarray(torques, dtype=float)
    if robot.coupled:
        G = _generalized_coupling(robot)
        M = G.T @ symmetric(pin.crba(model, data, q)) @ G
        bias = np.array(pin.nonLinearEffects(model, data, q, v_full))
        rhs = np.concatenate([np.zeros(G.shape[1] - len(tau)), tau]) - G.T @ (bias + passive)
        names = ["base"] * (G.shape[1] - len(robot.joints)) + robot.names
        if contacts:
            raise ModelError(f"{robot.description.path}: forward dynamics with contacts does "
                             "not yet handle mimic joints", "drop --contact, or the <mimic> tags")
        reduced = cholesky_solve(M, rhs, names, robot.description.path)
        return _motion(robot, state, G @ reduced, None, [], False)
    applied = robot.expand(tau) - passive  # the joints' own torques scattered (no coupling)
    if contacts:
        a_full, forces, redundant = constrained_forward(robot, q, v_full, applied, contacts)
        return _motion(robot, state, a_full, forces, contacts, redundant)
    if validate:
        M = symmetric(pin.crba(model, data, q))
        names = [j.name for j in sorted(robot.every_joint, key=lambda j: j.idx_v)]
        cholesky(M, ["base"] * (model.nv - len(names)) + names, robot.description.path)
    a_full = np.array(pin.aba(model, data, q, v_full, applied))
    if not np.isfinite(a_full).all():
        raise ModelError(f"{robot.description.path}: q̈ is not finite: the mass matrix is "
                         "singular or the inputs overflow")
    return _motion(robot, state, a_full, None, [], False)


def _generalized_coupling(robot: RobotModel) -> np.ndarray:
    """G with a floating base's six identity columns first: v_full = G [v_base, v]."""
    if not robot.floating:
        return robot.coupling
    G = np.zeros((robot.model.nv, 6 + len(robot.joints)))
    G[:6, :6] = np.eye(6)
    G[:, 6:] = robot.coupling
    return G


def _motion(robot: RobotModel, state: BaseState | None, a_full: np.ndarray,
            forces: np.ndarray | None, contacts: list[Contact], redundant: bool) -> Motion:
    """The user's view of Pinocchio's accelerations and constraint forces."""
    split = []
    start = 0
    for contact in contacts:
        assert forces is not None
        split.append(forces[start:start + contact.size])
        start += contact.size
    base = None if not robot.floating or state is None else world_acceleration(state,
                                                                               a_full[:6])
    return Motion(robot.gather(a_full), base, split, redundant)


def singular_joints(M: np.ndarray, names: list[str]) -> list[str]:
    """The joints a (nearly) singular M leaves without mass: a zero diagonal, else the
    joints of the eigenvector of the smallest eigenvalue; each name once (a floating
    base's six rows are all "base")."""
    diagonal = np.abs(np.diag(M))
    scale = max(float(diagonal.max(initial=0.0)), 1e-300)
    empty = [name for name, d in zip(names, diagonal, strict=True) if d <= 1e-12 * scale]
    if empty:
        return list(dict.fromkeys(empty))
    _, vectors = np.linalg.eigh(M)
    weights = np.abs(vectors[:, 0])
    return list(dict.fromkeys(name for name, w in zip(names, weights, strict=True)
                              if w >= 0.3 * weights.max()))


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
    n = M.shape[0] if M.ndim else 0
    vectors = {"--bias": bias, "--gravity-torque": gravity, "--tau": torques}
    if external is not None:
        vectors["--external-torque"] = external
    if n == 0 or M.shape != (n, n):
        shape = "×".join(str(size) for size in M.shape) or "one number"
        raise InputError(f"--mass-matrix: expected a square matrix, got {shape}",
                         "write rows separated by ';': \"4 1; 1 2\"")
    if not np.isfinite(M).all():
        raise InputError("--mass-matrix: values must be finite")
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
