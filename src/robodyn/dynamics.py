"""The calculations: inverse, forward, gravity and wrench torques, one state or a batch.

    τ = M(q) q̈ + C(q, q̇) q̇ + g(q) + J(q)ᵀ F_ext + τ_f

Every rigid-body algorithm is Pinocchio's (rnea, aba, crba, Coriolis, gravity,
Jacobians, rneaInParallel). Friction τ_f = damping·q̇ + friction·sign(q̇) is added here,
since Pinocchio's rnea and aba ignore it. F_ext is the wrench the robot exerts on its
environment at a frame, so it costs the joints Jᵀ F_ext.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from robodyn.errors import InputError
from robodyn.model import RobotModel
from robodyn.state import configuration, configurations

REFERENCES = ("world", "local", "local-world-aligned")


@dataclass(frozen=True)
class Wrench:
    """A wrench the robot exerts on its environment at a frame.

    Attributes:
        frame: the frame it acts at.
        force: [N]; moment: [N·m]; both in the axes of `reference`.
        reference: "local-world-aligned" (at the frame's origin, world axes), "local"
            (frame axes), or "world" (about the world origin, world axes).
    """

    frame: str
    force: np.ndarray
    moment: np.ndarray
    reference: str = "local-world-aligned"


@dataclass(frozen=True)
class InverseTerms:
    """Each term of the equation of motion at one state, per joint [N·m] or [N].

    Attributes:
        tau: the total, from Pinocchio's rnea plus the external and friction terms.
        inertial: M q̈; coriolis: C q̇; gravity: g; external: Jᵀ F_ext; friction: τ_f.
        mass_matrix: M (symmetric) and coriolis_matrix: C.
    """

    tau: np.ndarray
    inertial: np.ndarray
    coriolis: np.ndarray
    gravity: np.ndarray
    external: np.ndarray
    friction: np.ndarray
    mass_matrix: np.ndarray
    coriolis_matrix: np.ndarray


def _reference_frame(reference: str) -> Any:
    import pinocchio as pin

    try:
        return {
            "world": pin.WORLD,
            "local": pin.LOCAL,
            "local-world-aligned": pin.LOCAL_WORLD_ALIGNED,
        }[reference]
    except KeyError:
        raise InputError(f"unknown reference '{reference}'",
                         f"use one of {', '.join(REFERENCES)}") from None


def frame_jacobian(robot: RobotModel, positions: np.ndarray, frame: str,
                   reference: str) -> np.ndarray:
    """The 6×n Jacobian (linear rows first) of a frame at joint positions [rad] or [m]."""
    import pinocchio as pin

    frame_id = robot.frame_id(frame)
    q = configuration(robot, positions)
    return np.asarray(pin.computeFrameJacobian(
        robot.model, robot.data, q, frame_id, _reference_frame(reference)))


def wrench_torques(robot: RobotModel, positions: np.ndarray, wrench: Wrench) -> np.ndarray:
    """Jᵀ F: the joint torques [N·m] or [N] that balance a wrench exerted at a frame."""
    jacobian = frame_jacobian(robot, positions, wrench.frame, wrench.reference)
    return jacobian.T @ np.concatenate([wrench.force, wrench.moment])


def friction_torques(robot: RobotModel, velocities: np.ndarray) -> np.ndarray:
    """τ_f = damping·q̇ + friction·sign(q̇) per joint [N·m] or [N]; works on (…, n) arrays."""
    damping = np.array([joint.damping for joint in robot.joints])
    coulomb = np.array([joint.friction for joint in robot.joints])
    return damping * velocities + coulomb * np.sign(velocities)


def mass_matrix(robot: RobotModel, positions: np.ndarray) -> np.ndarray:
    """M(q), symmetric (Pinocchio's crba fills only the upper triangle) [kg·m²] or [kg]."""
    import pinocchio as pin

    upper = np.asarray(pin.crba(robot.model, robot.data, configuration(robot, positions)))
    return np.triu(upper) + np.triu(upper, 1).T


def gravity_torques(robot: RobotModel, positions: np.ndarray) -> np.ndarray:
    """g(q): the holding torques of a pose [N·m] or [N]."""
    import pinocchio as pin

    q = configuration(robot, positions)
    return np.array(pin.computeGeneralizedGravity(robot.model, robot.data, q))


def inverse_dynamics(
    robot: RobotModel,
    positions: np.ndarray,
    velocities: np.ndarray,
    accelerations: np.ndarray,
    *,
    wrench: Wrench | None = None,
    friction: bool = True,
) -> InverseTerms:
    """The torques a state requires, term by term.

    Args:
        robot: the model (with its payload and armature).
        positions: per joint [rad] or [m]; velocities [rad/s] or [m/s];
            accelerations [rad/s²] or [m/s²].
        wrench: a wrench the robot exerts, or None.
        friction: whether to add the URDF's damping and Coulomb friction.

    Returns:
        τ and each of its terms.
    """
    import pinocchio as pin

    model, data = robot.model, robot.data
    q = configuration(robot, positions)
    v = np.asarray(velocities, dtype=float)
    a = np.asarray(accelerations, dtype=float)
    rnea = np.array(pin.rnea(model, data, q, v, a))
    n = len(robot.joints)
    external = np.zeros(n) if wrench is None else wrench_torques(robot, positions, wrench)
    friction_term = friction_torques(robot, v) if friction else np.zeros(n)
    M = mass_matrix(robot, positions)
    C = np.array(pin.computeCoriolisMatrix(model, data, q, v))
    g = np.array(pin.computeGeneralizedGravity(model, data, q))
    return InverseTerms(
        tau=rnea + external + friction_term,
        inertial=M @ a,
        coriolis=C @ v,
        gravity=g,
        external=external,
        friction=friction_term,
        mass_matrix=M,
        coriolis_matrix=C,
    )


def forward_dynamics(
    robot: RobotModel,
    positions: np.ndarray,
    velocities: np.ndarray,
    torques: np.ndarray,
    *,
    wrench: Wrench | None = None,
    friction: bool = True,
) -> np.ndarray:
    """q̈ from τ by Pinocchio's ABA [rad/s²] or [m/s²].

    Solves M q̈ = τ − C q̇ − g − Jᵀ F_ext − τ_f. Coulomb friction uses sign(0) = 0:
    a joint at rest feels no friction (stiction is not modelled).
    """
    import pinocchio as pin

    q = configuration(robot, positions)
    v = np.asarray(velocities, dtype=float)
    effective = np.asarray(torques, dtype=float).copy()
    if wrench is not None:
        effective -= wrench_torques(robot, positions, wrench)
    if friction:
        effective -= friction_torques(robot, v)
    return np.array(pin.aba(robot.model, robot.data, q, v, effective))


def inverse_dynamics_batch(
    robot: RobotModel,
    positions: np.ndarray,
    velocities: np.ndarray,
    accelerations: np.ndarray,
    *,
    friction: bool = True,
    threads: int = 2,
) -> np.ndarray:
    """τ for many states at once with Pinocchio's rneaInParallel.

    Args:
        positions, velocities, accelerations: shape (N, n_joints), SI per joint.
        friction: whether to add the URDF friction.
        threads: worker threads.

    Returns:
        τ of shape (N, n_joints) [N·m] or [N].
    """
    import pinocchio as pin

    count = positions.shape[0]
    q = np.asfortranarray(configurations(robot, positions))
    v = np.asfortranarray(velocities.T, dtype=float)
    a = np.asfortranarray(accelerations.T, dtype=float)
    pool = pin.ModelPool(robot.model, max(1, threads))
    # The form that fills a given output array corrupts the heap when nv = 1 (pin 4.1:
    # "free(): invalid pointer"); the returning form squeezes a dimension of size 1.
    tau = np.asarray(pin.rneaInParallel(max(1, threads), pool, q, v, a))
    result = tau.reshape(robot.model.nv, count).T
    if friction:
        result = result + friction_torques(robot, velocities)
    return result


def solve_forward(
    mass_matrix: np.ndarray,
    bias: np.ndarray,
    gravity: np.ndarray,
    torques: np.ndarray,
    external: np.ndarray | None = None,
) -> np.ndarray:
    """q̈ of M q̈ = τ − c − g − τ_ext, by a Cholesky solve (M⁻¹ is never formed).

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
    return np.linalg.solve(L.T, np.linalg.solve(L, rhs))
