"""The controllers every arm is built on: joint torques τ(t, q, q̇) from the model.

- `NoTorque` ("none"): τ = 0; the arm falls.
- `GravityCompensation` ("gravity"): τ = g(q) + Jᵀ F_ext, the holding torques; the arm
  holds any pose it starts from at rest.
- `PDGravity` ("pd-gravity"): τ = Kp (q_d − q) + Kd (q̇_d − q̇) + g(q) + Jᵀ F_ext; about a
  target the error obeys M(q*) ë + (Kd + B) ė + Kp e = 0 (B the URDF's viscous damping).
- `ComputedTorque` ("computed-torque"): τ = M(q) (q̈_d + Kd (q̇_d − q̇) + Kp (q_d − q))
  + C(q, q̇) q̇ + g(q) + Jᵀ F_ext + τ_f; the error obeys ë + Kd ė + Kp e = 0 exactly. τ_f
  is the plant's damping·q̇ + friction·sign(q̇), except that a joint at rest takes its
  Coulomb friction in the direction its reference moves (`coulomb_direction`): static
  friction would otherwise hold it while the reference leaves.

The model-based terms use the robot as loaded (payload, rotors, friction, the wrench the
robot exerts at a frame): the same numbers `robodyn gravity` and `robodyn inverse` print.
Errors are plain differences of joint values (a continuous joint's angle counts turns).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from robodyn.dynamics.simulation.references import Reference, Target
from robodyn.dynamics.terms import gravity_torques, mass_matrix, required_torques
from robodyn.dynamics.wrench import Wrench, wrench_torques
from robodyn.model import RobotModel
from robodyn.values import units

CONTROLLERS = ("none", "gravity", "pd-gravity", "computed-torque")

#: Per controller, the kinds of Kp and Kd for (revolute or continuous, prismatic) joints.
GAIN_KINDS: dict[str, dict[str, tuple[units.Kind, units.Kind]]] = {
    "pd-gravity": {"kp": (units.STIFFNESS, units.LINEAR_STIFFNESS),
                   "kd": (units.DAMPING, units.LINEAR_DAMPING)},
    "computed-torque": {"kp": (units.RATE_SQUARED, units.RATE_SQUARED),
                        "kd": (units.RATE, units.RATE)},
}

Aim = Target | Reference


class Controller:
    """τ(t, q, q̇) [N·m] or [N] per joint, and the positions it aims at."""

    name = "none"

    def torques(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        """The commanded joint torques at time t [s] and state (q, q̇), SI."""
        raise NotImplementedError

    def desired(self, t: float) -> np.ndarray | None:
        """The positions it aims at, at time t [rad] or [m]; None without an aim."""
        return None


class NoTorque(Controller):
    """τ = 0."""

    name = "none"

    def __init__(self, joints: int) -> None:
        self._zero = np.zeros(joints)

    def torques(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        return self._zero


class GravityCompensation(Controller):
    """τ = g(q) + Jᵀ F_ext: the holding torques of the pose, which it aims to keep.

    Args:
        robot: the model; hold: the pose it starts from [rad] or [m];
        wrench: the wrench the robot exerts at a frame, or None.
    """

    name = "gravity"

    def __init__(self, robot: RobotModel, hold: np.ndarray, wrench: Wrench | None) -> None:
        self.robot, self.hold, self.wrench = robot, np.asarray(hold, dtype=float), wrench

    def torques(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        return holding_torques(self.robot, q, self.wrench)

    def desired(self, t: float) -> np.ndarray:
        return self.hold


@dataclass(frozen=True)
class Gains:
    """Proportional and derivative gains per joint, SI.

    Attributes:
        kp, kd: for pd-gravity [N·m/rad] and [N·m·s/rad] ([N/m], [N·s/m] prismatic);
            for computed-torque [1/s²] and [1/s].
    """

    kp: np.ndarray
    kd: np.ndarray


class PDGravity(Controller):
    """τ = Kp (q_d − q) + Kd (q̇_d − q̇) + g(q) + Jᵀ F_ext.

    Args:
        robot: the model; aim: a target or a reference; gains: Kp, Kd;
        wrench: the wrench the robot exerts at a frame, or None.
    """

    name = "pd-gravity"

    def __init__(self, robot: RobotModel, aim: Aim, gains: Gains,
                 wrench: Wrench | None) -> None:
        self.robot, self.aim, self.gains, self.wrench = robot, aim, gains, wrench

    def torques(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        q_d, qd_d, _ = self.aim.at(t)
        feedback = self.gains.kp * (q_d - q) + self.gains.kd * (qd_d - qd)
        return feedback + holding_torques(self.robot, q, self.wrench)

    def desired(self, t: float) -> np.ndarray:
        return self.aim.at(t)[0]


class ComputedTorque(Controller):
    """τ = inverse dynamics of (q, q̇, q̈_d + Kd (q̇_d − q̇) + Kp (q_d − q)), its Coulomb
    friction taken in the direction the joint is to move (`coulomb_direction`).

    Args:
        robot: the model; aim: a target or a reference; gains: Kp [1/s²], Kd [1/s];
        wrench: the wrench the robot exerts at a frame, or None;
        friction: whether to cancel the URDF's friction (as the plant feels it).
    """

    name = "computed-torque"

    def __init__(self, robot: RobotModel, aim: Aim, gains: Gains, wrench: Wrench | None,
                 friction: bool) -> None:
        self.robot, self.aim, self.gains = robot, aim, gains
        self.wrench, self.friction = wrench, friction
        coulomb = robot.joint_friction()[1]
        self._coulomb = coulomb if friction and coulomb.any() else None

    def torques(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        q_d, qd_d, qdd_d = self.aim.at(t)
        command = qdd_d + self.gains.kd * (qd_d - qd) + self.gains.kp * (q_d - q)
        tau = required_torques(self.robot, q, qd, command, wrench=self.wrench,
                               friction=self.friction)
        if self._coulomb is None or (qd != 0).all():
            return tau
        return tau + break_away(self.robot, self._coulomb, qd,
                                coulomb_direction(qd, qd_d, qdd_d))

    def desired(self, t: float) -> np.ndarray:
        return self.aim.at(t)[0]


def coulomb_direction(qd: np.ndarray, qd_ref: np.ndarray, qdd_ref: np.ndarray
                      ) -> np.ndarray:
    """The direction (−1, 0, 1) per joint in which computed torque takes Coulomb friction.

    A sliding joint feels friction·sign(q̇), so that is what cancels it exactly. A joint at
    rest (q̇ = 0, held by static friction) feels none until it breaks away, so sign(q̇) = 0
    would leave it held until the feedback alone exceeds its Coulomb level: it is given
    the friction of the way its reference moves, sign(q̇_ref) (sign(q̈_ref) where the
    reference itself is momentarily at rest: the way it is about to move), which breaks
    it away as the reference leaves.
    """
    reference = np.sign(qd_ref)
    reference = np.where(reference == 0, np.sign(qdd_ref), reference)
    return np.where(qd == 0, reference, np.sign(qd))


def break_away(robot: RobotModel, coulomb: np.ndarray, qd: np.ndarray,
               direction: np.ndarray) -> np.ndarray:
    """The Coulomb torque [N·m] or [N] per user joint that `direction` adds to
    friction·sign(q̇): Gᵀ friction·(sign(G d) − sign(G q̇)), nonzero at joints at rest."""
    moving, wanted = robot.expand(qd), robot.expand(direction)
    return robot.reduce(coulomb * (np.sign(wanted) - np.sign(moving)))


def holding_torques(robot: RobotModel, q: np.ndarray, wrench: Wrench | None) -> np.ndarray:
    """g(q) + Jᵀ F_ext [N·m] or [N]: what holds the pose at rest."""
    tau = gravity_torques(robot, q)
    return tau if wrench is None else tau + wrench_torques(robot, q, wrench)


def viscous_damping(robot: RobotModel) -> np.ndarray:
    """The URDF's viscous damping per user joint, diag(Gᵀ B G) [N·m·s/rad] or [N·s/m]."""
    damping = np.zeros(robot.model.nv)
    for joint in robot.every_joint:
        damping[joint.idx_v] = joint.damping
    return np.diag(robot.reduce_matrix(np.diag(damping))).copy()


def critical_damping(robot: RobotModel, controller: str, q: np.ndarray,
                     kp: np.ndarray) -> np.ndarray:
    """Kd for a damping ratio of 1 in the decoupled linearisation about q.

    pd-gravity: 2 √(Kp M_ii(q)) [N·m·s/rad]; computed-torque: 2 √Kp [1/s].
    """
    if controller == "computed-torque":
        return 2 * np.sqrt(kp)
    return 2 * np.sqrt(kp * np.diag(mass_matrix(robot, q)))


def linearised(robot: RobotModel, controller: str, q: np.ndarray, gains: Gains,
               friction: bool) -> tuple[np.ndarray, np.ndarray]:
    """The natural frequency ω_n [rad/s] and damping ratio ζ per joint of the closed loop.

    pd-gravity, decoupled about q: M_ii ë + (Kd + B_ii) ė + Kp e = 0, so ω_n = √(Kp/M_ii)
    and ζ = (Kd + B_ii) / (2 √(Kp M_ii)) (Coulomb friction left out; exact for one joint
    without friction). computed-torque: ë + Kd ė + Kp e = 0, ω_n = √Kp, ζ = Kd / (2 √Kp).
    """
    kp, kd = gains.kp, gains.kd
    with np.errstate(divide="ignore", invalid="ignore"):
        if controller == "computed-torque":
            return np.sqrt(kp), kd / (2 * np.sqrt(kp))
        inertia = np.diag(mass_matrix(robot, q))
        damping = kd + (viscous_damping(robot) if friction else 0.0)
        return np.sqrt(kp / inertia), damping / (2 * np.sqrt(kp * inertia))
