"""The terms of the equation of motion at one state, in the user's joints.

    τ = M(q) q̈ + C(q, q̇) q̇ + g(q) + J(q)ᵀ F_ext + τ_f

Every rigid-body algorithm is Pinocchio's (rnea, crba, Coriolis, gravity); each runs on
the uncoupled model, in its full velocity space (a floating base's six first), and is
projected through the coupling G of mimic joints. Friction τ_f = damping·q̇ +
friction·sign(q̇) is added here, per joint of the model (mimic joints included), since
Pinocchio's rnea and aba ignore it. With contacts, the contact forces' share −Jᵀ f is a
term of its own.
"""

from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from robodyn.model import RobotModel, symmetric

if TYPE_CHECKING:
    from robodyn.dynamics.base import BaseState
    from robodyn.dynamics.contacts import Balance, Contact, ContactMotion
    from robodyn.dynamics.wrench import Wrench


class InverseTerms(NamedTuple):
    """Each term of the equation of motion at one state, per joint [N·m] or [N].

    Attributes:
        tau: the total, from Pinocchio's rnea plus the external and friction terms.
        inertial: M q̈; coriolis: C q̇; gravity: g; external: Jᵀ F_ext; friction: τ_f.
        mass_matrix: M (symmetric) and coriolis_matrix: C, in the user's joints.
        contact: −Jᵀ f of the contact forces, per joint (zero without contacts).
        base_wrench: for a floating base, what the environment must still apply to it
            (world axes, about its origin: fx fy fz [N], mx my mz [N·m]); zero when the
            contacts hold the robot.
        balance: the contact forces and whether they hold the pose, or None.
        contact_motion: how each contact frame moves in the state (`contacts.ContactMotion`:
            a held contact neither moves nor accelerates), or None.
    """

    tau: np.ndarray
    inertial: np.ndarray
    coriolis: np.ndarray
    gravity: np.ndarray
    external: np.ndarray
    friction: np.ndarray
    mass_matrix: np.ndarray
    coriolis_matrix: np.ndarray
    contact: np.ndarray = np.zeros(0)  # never written to: a default shared safely
    base_wrench: np.ndarray | None = None
    balance: "Balance | None" = None
    contact_motion: "list[ContactMotion] | None" = None


def friction_forces(robot: RobotModel, v: np.ndarray) -> np.ndarray:
    """damping·q̇ + friction·sign(q̇) + offset per joint of Pinocchio's model (the base
    feels none); the offset is a rotor side file's constant torque (0 by default).

    Args:
        v: (…, nv) Pinocchio's velocities; sign(0) = 0, so a joint at rest feels no
            Coulomb friction (stiction is not modelled).
    """
    damping, coulomb = robot.joint_friction()
    return damping * v + coulomb * np.sign(v) + robot.torque_offsets()


def joint_offsets(robot: RobotModel) -> np.ndarray:
    """The constant torque offsets per joint of Pinocchio's model [N·m] or [N] (nv,)."""
    return robot.torque_offsets()


def friction_torques(robot: RobotModel, velocities: np.ndarray) -> np.ndarray:
    """τ_f = Gᵀ (damping·q̇ + friction·sign(q̇) + offset) per user joint [N·m] or [N].

    Args:
        velocities: (…, n) user joint velocities [rad/s] or [m/s].
    """
    return robot.reduce(friction_forces(robot, robot.expand(velocities)))


def mass_matrix(robot: RobotModel, positions: np.ndarray) -> np.ndarray:
    """M(q) = Gᵀ M_full G, symmetric, [kg·m²] or [kg] per joint pair."""
    full = pin.crba(robot.model, robot.data, robot.configuration(positions))
    return robot.reduce_matrix(symmetric(full))


def gravity_torques(robot: RobotModel, positions: np.ndarray,
                    base: np.ndarray | None = None) -> np.ndarray:
    """g(q): the holding torques of a pose [N·m] or [N] (a floating base's pose x y z qx qy
    qz qw, held by the world)."""
    q = robot.configuration(positions, base)
    return robot.reduce(pin.computeGeneralizedGravity(robot.model, robot.data, q))  # a copy


def required_torques(
    robot: RobotModel,
    positions: np.ndarray,
    velocities: np.ndarray,
    accelerations: np.ndarray,
    *,
    wrench: "Wrench | None" = None,
    friction: bool = True,
) -> np.ndarray:
    """τ = rnea(q, q̇, q̈) + Jᵀ F_ext + τ_f [N·m] or [N], without the separate terms.

    The τ of `inverse_dynamics`, at the cost of one rnea (for control loops).
    """
    if robot.identity_coordinates:  # Pinocchio reads the vectors as they are
        q = np.asarray(positions, dtype=float)
        v_full = np.asarray(velocities, dtype=float)
        a_full = np.asarray(accelerations, dtype=float)
    else:
        q, v_full = robot.configuration(positions), robot.expand(np.asarray(velocities,
                                                                            dtype=float))
        a_full = robot.expand(accelerations)
    full = np.array(pin.rnea(robot.model, robot.data, q, v_full, a_full))
    if wrench is not None:
        full += wrench.forces(robot, q)
    if friction:
        full += friction_forces(robot, v_full)
    return full if robot.identity_coordinates else robot.reduce(full)


def inverse_dynamics(
    robot: RobotModel,
    positions: np.ndarray,
    velocities: np.ndarray,
    accelerations: np.ndarray,
    *,
    wrench: "Wrench | None" = None,
    friction: bool = True,
    base: "BaseState | None" = None,
    contacts: "list[Contact] | None" = None,
    friction_coefficient: float = 0.5,
) -> InverseTerms:
    """The torques a state requires, term by term.

    Args:
        robot: the model (with its payload and armature).
        positions: per joint [rad] or [m]; velocities [rad/s] or [m/s];
            accelerations [rad/s²] or [m/s²].
        wrench: a wrench the robot exerts, or None.
        friction: whether to add the URDF's damping and Coulomb friction.
        base: a floating base's pose, twist and acceleration (world axes); None: at rest
            at the origin.
        contacts: where the environment carries a floating robot (their forces balance
            the base; see `contacts.balance`); friction_coefficient: their μ.

    Returns:
        τ and each of its terms; M q̈ + C q̇ + g + Jᵀ F_ext + τ_f + contact equals τ to
        rounding; for a floating base, the wrench the base needs and the contact forces.
    """
    model, data = robot.model, robot.data
    v, a = np.asarray(velocities, dtype=float), np.asarray(accelerations, dtype=float)
    state = None
    if robot.floating:
        # dispatch point: a floating base's and the contacts' modules load only for a
        # floating robot (a fixed base's gravity and inverse load neither)
        from robodyn.dynamics import base as floating

        state = base if base is not None else floating.BaseState.at_rest()
        q = floating.configuration(robot, positions, state)
        v_full = floating.full_velocity(robot, state, v)
        a_full = floating.full_acceleration(robot, state, a)
    else:
        q, v_full, a_full = robot.configuration(positions), robot.expand(v), robot.expand(a)
    rnea = np.array(pin.rnea(model, data, q, v_full, a_full))
    external = np.zeros(model.nv)
    if wrench is not None:
        external = wrench.forces(robot, q)
    friction_term = friction_forces(robot, v_full) if friction else np.zeros(model.nv)
    M_full = symmetric(pin.crba(model, data, q))
    C_full = np.array(pin.computeCoriolisMatrix(model, data, q, v_full))
    g_full = np.array(pin.computeGeneralizedGravity(model, data, q))
    total = rnea + external + friction_term
    balanced = None
    moving = None
    contact_term = np.zeros(model.nv)
    if contacts:
        from robodyn.dynamics.contacts import balance, contact_motion  # dispatch point

        balanced = balance(robot, q, total, contacts, friction_coefficient)
        moving = contact_motion(robot, q, v_full, a_full, contacts)
        contact_term = balanced.joint_forces - total
        total = balanced.joint_forces
    return InverseTerms(
        tau=robot.reduce(total),
        inertial=robot.reduce(M_full @ a_full),
        coriolis=robot.reduce(C_full @ v_full),
        gravity=robot.reduce(g_full),
        external=robot.reduce(external),
        friction=robot.reduce(friction_term),
        mass_matrix=robot.reduce_matrix(M_full),
        coriolis_matrix=robot.reduce_matrix(C_full),
        contact=robot.reduce(contact_term),
        base_wrench=None if state is None else floating.world_wrench(state, total[:6]),
        balance=balanced,
        contact_motion=moving,
    )
