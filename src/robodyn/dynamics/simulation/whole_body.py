"""The controllers of a floating robot: joint torques from the whole-body model.

The state is the floating plant's (`dynamics.simulation.floating_plant`): base pose and twist, then
the user's joints; the base is unactuated, so every law commands the joints only.

- "gravity": the torques that hold the posture at rest. On contacts, the standing
  torques of `robodyn gravity --base floating --contact …` at the current pose (the
  minimum-norm contact forces balance the base; the joint rows are τ): a robot started at
  rest stands still. Without contacts, the torques that keep the joints still while the
  base falls freely (zero in uniform gravity without a wrench: a falling body has no
  internal forces).
- "pd-gravity": Kp (q_d − q) + Kd (q̇_d − q̇) + the gravity law's torques.
- "computed-torque" (contacts only): the joint accelerations q̈* = q̈_d + Kd ė + Kp e,
  the base acceleration that keeps the contacts still (least squares: the closest the
  contacts allow), and the whole-body inverse dynamics of that motion with the
  minimum-norm contact forces. Without contacts the base's motion is not commanded by
  anything, so the law is refused (`require_contacts`).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from robodyn.dynamics.contacts import Contact, jacobian
from robodyn.dynamics.simulation.controllers import Aim, Controller, Gains
from robodyn.dynamics.simulation.floating_plant import (
    POSE,
    TWIST,
    FloatingPlant,
    friction_torques,
)
from robodyn.dynamics.wrench import Wrench, wrench_forces
from robodyn.errors import InputError
from robodyn.model import RobotModel, symmetric


def require_contacts(controller: str, contacts: list[Contact]) -> None:
    """Refuse computed-torque of a floating robot without contacts.

    Raises:
        InputError: saying why.
    """
    if controller == "computed-torque" and not contacts:
        raise InputError("--controller computed-torque: a floating base without contacts is "
                         "underactuated (no torque commands its six degrees of freedom), so "
                         "its motion cannot be computed-torque controlled",
                         "give --contact FRAME… (the feet it stands on), or use pd-gravity")


class _WholeBody(Controller):
    """What the floating laws share: the plant's coordinates and the holding torques."""

    def __init__(self, plant: FloatingPlant, wrench: Wrench | None) -> None:
        self.plant, self.wrench = plant, wrench
        self.robot = plant.robot
        # A direct plant (no contacts, no wrench, joints in order: the state's positions
        # are the configuration) takes the base's columns of sym(M) out of one crba.
        self._columns = _base_columns(self.robot.model.nv) if plant.direct else None

    def _external(self, config: np.ndarray) -> np.ndarray:
        """Jᵀ F of the wrench the robot exerts, as generalized forces (nv)."""
        if self.wrench is None:
            return np.zeros(self.robot.model.nv)
        return wrench_forces(self.robot, config, self.wrench)

    def _joint_torques(self, config: np.ndarray, full: np.ndarray,
                       base_free: bool) -> np.ndarray:
        """The user's joint torques of generalized forces `full` [N·m] or [N]: the contact
        forces (minimum norm) take what the base rows need; without contacts and with
        `base_free`, the base accelerates as the base rows say instead."""
        robot = self.robot
        contacts = self.plant.contacts
        if contacts:
            J = jacobian(robot, config, contacts)
            forces = np.linalg.lstsq(J[:, :6].T, full[:6], rcond=1e-12)[0]
            return robot.reduce(full - J.T @ forces)
        if base_free:  # M_bb a_b = −full_b; the joints feel M_jb a_b
            M = symmetric(pin.crba(robot.model, robot.data, config))
            a_base = np.linalg.solve(M[:6, :6], -full[:6])
            return robot.reduce(full + M[:, :6] @ a_base)
        return robot.reduce(full)

    def holding(self, q: np.ndarray) -> np.ndarray:
        """The torques that hold the posture of state positions q at rest [N·m] or [N]."""
        robot = self.robot
        if self._columns is not None:  # `_joint_torques`' arithmetic with base_free, bit for bit
            model, data = robot.model, robot.data
            full = pin.computeGeneralizedGravity(model, data, q) + 0.0  # (+ no wrench)
            columns = pin.crba(model, data, q).take(self._columns) + 0.0  # sym(M)[:, :6]
            a_base = np.linalg.solve(columns[:6], -full[:6])
            return (full + columns @ a_base)[TWIST:]
        config = robot.configuration(q[POSE:], q[:POSE])
        full = np.array(pin.computeGeneralizedGravity(robot.model, robot.data, config))
        return self._joint_torques(config, full + self._external(config), base_free=True)


class WholeBodyGravity(_WholeBody):
    """The holding torques of the current posture; it aims at the start's joints."""

    name = "gravity"

    def __init__(self, plant: FloatingPlant, hold: np.ndarray, wrench: Wrench | None) -> None:
        super().__init__(plant, wrench)
        self.hold = np.asarray(hold, dtype=float)

    def torques(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        return self.holding(q)

    def desired(self, t: float) -> np.ndarray:
        return self.hold


class WholeBodyPD(_WholeBody):
    """Kp (q_d − q) + Kd (q̇_d − q̇) + the holding torques, on the joints."""

    name = "pd-gravity"

    def __init__(self, plant: FloatingPlant, aim: Aim, gains: Gains,
                 wrench: Wrench | None) -> None:
        super().__init__(plant, wrench)
        self.aim, self.gains = aim, gains

    def torques(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        q_d, qd_d, _ = self.aim.at(t)
        feedback = self.gains.kp * (q_d - q[POSE:]) + self.gains.kd * (qd_d - qd[TWIST:])
        return feedback + self.holding(q)

    def desired(self, t: float) -> np.ndarray:
        return self.aim.at(t)[0]


class WholeBodyComputedTorque(_WholeBody):
    """Whole-body inverse dynamics of q̈* = q̈_d + Kd ė + Kp e, the base kept on the
    contacts.

    Args:
        plant: the floating plant (with contacts); aim, gains: as for fixed bases
            ([1/s²], [1/s]); wrench: the wrench the robot exerts, or None;
        friction: whether to cancel the URDF's friction (as the plant feels it).
    """

    name = "computed-torque"

    def __init__(self, plant: FloatingPlant, aim: Aim, gains: Gains, wrench: Wrench | None,
                 friction: bool) -> None:
        super().__init__(plant, wrench)
        require_contacts(self.name, plant.contacts)
        self.aim, self.gains, self.friction = aim, gains, friction

    def torques(self, t: float, q: np.ndarray, qd: np.ndarray) -> np.ndarray:
        robot = self.robot
        q_d, qd_d, qdd_d = self.aim.at(t)
        command = qdd_d + self.gains.kd * (qd_d - qd[TWIST:]) + self.gains.kp * (q_d - q[POSE:])
        config, v = self.plant.pinocchio_state(q, qd)
        a = robot.expand(command)
        a[:6] = self._base_acceleration(config, v, a)
        full = np.array(pin.rnea(robot.model, robot.data, config, v, a))
        tau = self._joint_torques(config, full + self._external(config), base_free=False)
        if self.friction:
            tau = tau + friction_torques(robot, qd[TWIST:])
        return tau

    def _base_acceleration(self, config: np.ndarray, v: np.ndarray, a: np.ndarray
                           ) -> np.ndarray:
        """The base acceleration (Pinocchio's, base axes) that keeps the contacts still
        under joint accelerations a (least squares)."""
        J = jacobian(self.robot, config, self.plant.contacts)
        drift = _contact_drift(self.robot, config, v, self.plant.contacts)
        return np.linalg.lstsq(J[:, :6], -(J[:, 6:] @ a[6:] + drift), rcond=1e-12)[0]

    def desired(self, t: float) -> np.ndarray:
        return self.aim.at(t)[0]


def _base_columns(nv: int) -> np.ndarray:
    """Flat indices into crba's matrix (nv × nv, upper triangle filled) of the symmetric
    matrix's first six columns, (nv, 6): entry (i, j) is M[min(i, j), max(i, j)]."""
    rows, columns = np.meshgrid(np.arange(nv), np.arange(6), indexing="ij")
    return np.minimum(rows, columns) * nv + np.maximum(rows, columns)


def _contact_drift(robot: RobotModel, config: np.ndarray, v: np.ndarray,
                   contacts: list[Contact]) -> np.ndarray:
    """J̇ q̇ of the stacked contacts (world axes): a point's classical acceleration, a 6d
    contact's spatial one, at q̈ = 0."""
    model, data = robot.model, robot.data
    pin.forwardKinematics(model, data, config, v, np.zeros(model.nv))
    pin.updateFramePlacements(model, data)
    rows = []
    for contact in contacts:
        frame = robot.frame_id(contact.frame, "--contact")
        if contact.kind == "point":
            rows.append(np.array(pin.getFrameClassicalAcceleration(
                model, data, frame, pin.LOCAL_WORLD_ALIGNED).linear))
        else:
            rows.append(np.array(pin.getFrameAcceleration(
                model, data, frame, pin.LOCAL_WORLD_ALIGNED).vector))
    return np.concatenate(rows)
