"""The terms of the equation of motion at one state, in the user's joints.

    τ = M(q) q̈ + C(q, q̇) q̇ + g(q) + J(q)ᵀ F_ext + τ_f

Every rigid-body algorithm is Pinocchio's (rnea, crba, Coriolis, gravity); each runs on
the uncoupled model and is projected through the coupling G of mimic joints. Friction
τ_f = damping·q̇ + friction·sign(q̇) is added here, per joint of the model (mimic
joints included), since Pinocchio's rnea and aba ignore it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robodyn.dynamics.wrench import Wrench, wrench_torques
from robodyn.model import RobotModel


@dataclass(frozen=True)
class InverseTerms:
    """Each term of the equation of motion at one state, per joint [N·m] or [N].

    Attributes:
        tau: the total, from Pinocchio's rnea plus the external and friction terms.
        inertial: M q̈; coriolis: C q̇; gravity: g; external: Jᵀ F_ext; friction: τ_f.
        mass_matrix: M (symmetric) and coriolis_matrix: C, in the user's joints.
    """

    tau: np.ndarray
    inertial: np.ndarray
    coriolis: np.ndarray
    gravity: np.ndarray
    external: np.ndarray
    friction: np.ndarray
    mass_matrix: np.ndarray
    coriolis_matrix: np.ndarray


def friction_torques(robot: RobotModel, velocities: np.ndarray) -> np.ndarray:
    """τ_f = Gᵀ (damping·q̇ + friction·sign(q̇)) per user joint [N·m] or [N].

    Args:
        velocities: (…, n) user joint velocities [rad/s] or [m/s]; sign(0) = 0, so a
            joint at rest feels no Coulomb friction (stiction is not modelled).
    """
    damping = np.zeros(robot.model.nv)
    coulomb = np.zeros(robot.model.nv)
    for joint in robot.every_joint:
        damping[joint.idx_v] = joint.damping
        coulomb[joint.idx_v] = joint.friction
    v = robot.expand(velocities)
    return robot.reduce(damping * v + coulomb * np.sign(v))


def symmetric(upper: np.ndarray) -> np.ndarray:
    """The symmetric matrix of Pinocchio's crba, which fills only the upper triangle."""
    upper = np.asarray(upper)
    return np.triu(upper) + np.triu(upper, 1).T


def mass_matrix(robot: RobotModel, positions: np.ndarray) -> np.ndarray:
    """M(q) = Gᵀ M_full G, symmetric, [kg·m²] or [kg] per joint pair."""
    import pinocchio as pin

    full = pin.crba(robot.model, robot.data, robot.configuration(positions))
    return robot.reduce_matrix(symmetric(full))


def gravity_torques(robot: RobotModel, positions: np.ndarray) -> np.ndarray:
    """g(q): the holding torques of a pose [N·m] or [N]."""
    import pinocchio as pin

    q = robot.configuration(positions)
    return robot.reduce(np.array(pin.computeGeneralizedGravity(robot.model, robot.data, q)))


def required_torques(
    robot: RobotModel,
    positions: np.ndarray,
    velocities: np.ndarray,
    accelerations: np.ndarray,
    *,
    wrench: Wrench | None = None,
    friction: bool = True,
) -> np.ndarray:
    """τ = rnea(q, q̇, q̈) + Jᵀ F_ext + τ_f [N·m] or [N], without the separate terms.

    The τ of `inverse_dynamics`, at the cost of one rnea (for control loops).
    """
    import pinocchio as pin

    q = robot.configuration(positions)
    v = np.asarray(velocities, dtype=float)
    tau = robot.reduce(np.array(pin.rnea(robot.model, robot.data, q, robot.expand(v),
                                         robot.expand(accelerations))))
    if wrench is not None:
        tau = tau + wrench_torques(robot, positions, wrench)
    if friction:
        tau = tau + friction_torques(robot, v)
    return tau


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
        τ and each of its terms; M q̈ + C q̇ + g equals Pinocchio's rnea to rounding.
    """
    import pinocchio as pin

    model, data = robot.model, robot.data
    q = robot.configuration(positions)
    v = np.asarray(velocities, dtype=float)
    a = np.asarray(accelerations, dtype=float)
    v_full, a_full = robot.expand(v), robot.expand(a)
    rnea = robot.reduce(np.array(pin.rnea(model, data, q, v_full, a_full)))
    n = len(robot.joints)
    external = np.zeros(n) if wrench is None else wrench_torques(robot, positions, wrench)
    friction_term = friction_torques(robot, v) if friction else np.zeros(n)
    M = robot.reduce_matrix(symmetric(pin.crba(model, data, q)))
    C = robot.reduce_matrix(np.array(pin.computeCoriolisMatrix(model, data, q, v_full)))
    g = robot.reduce(np.array(pin.computeGeneralizedGravity(model, data, q)))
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
