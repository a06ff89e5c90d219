"""Contacts: the forces feet, wheels or a hand on a wall must carry for a floating robot.

A contact force here is what the environment applies to the robot, in world axes, at the
contact frame's origin (a 6d contact adds a moment about it). The whole body balances
when Pinocchio's generalized forces τ_full = rnea(q, q̇, q̈) are Sᵀ τ + Σ J_cᵀ f_c: the
six base rows, J_c,baseᵀ f = τ_base, fix the contact forces (their minimum-norm solution
by an SVD least squares: rotation invariant, exactly frictionless on coplanar feet, and
what Pinocchio's constrained dynamics returns for redundant contacts); the joint rows
then give τ. A pose is not held when no forces balance the base (a residual above 1e-9
of the load) or when a contact must pull (an LP then says whether any push-only
distribution exists). Forward dynamics with contacts is Pinocchio's constraintDynamics.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from robodyn.errors import InputError, ModelError, OptionError
from robodyn.model import RobotModel

KINDS = ("point", "6d")
BALANCE = 1e-9  # relative residual of the base rows above which nothing balances the base


@dataclass(frozen=True)
class Contact:
    """A frame in contact with the environment: "point" (a force) or "6d" (and a moment)."""

    frame: str
    kind: str = "point"

    @property
    def size(self) -> int:
        return 3 if self.kind == "point" else 6

    @staticmethod
    def parse(text: str) -> Contact:
        """FRAME, FRAME:point or FRAME:6d."""
        frame, _, kind = text.rpartition(":") if ":" in text else (text, "", "point")
        if kind not in KINDS:
            raise InputError(f"--contact {text}: the kind '{kind}' is neither point nor 6d",
                             "write FRAME, FRAME:point or FRAME:6d")
        return Contact(frame, kind)


@dataclass(frozen=True)
class ContactForce:
    """What the environment applies to the robot at one contact, world axes.

    Attributes:
        contact: the contact.
        force: [N]; moment: [N·m] about the frame origin (6d only, else None).
        normal_force: along the ground's normal (against gravity) [N].
        friction_ratio: |f_t| / f_n (inf when f_n ≤ 0).
        cop: a 6d contact's centre of pressure in its frame's x, y [m], or None.
    """

    contact: Contact
    force: np.ndarray
    moment: np.ndarray | None
    normal_force: float
    friction_ratio: float
    cop: np.ndarray | None

    @property
    def pulls(self) -> bool:
        return self.normal_force < -BALANCE * max(1.0, float(np.abs(self.force).max()))


@dataclass(frozen=True)
class Balance:
    """How the contacts carry the robot.

    Attributes:
        forces: one per contact.
        joint_forces: Pinocchio's generalized forces after the contacts' (nv; base rows
            are the residual the base still needs).
        residual: |J_bᵀ f − τ_base| / max(1, |τ_base|).
        held: whether the contacts hold the pose with push-only forces.
        reason: why not, or "".
        redundant: whether the contact forces are not unique (minimum norm chosen).
    """

    forces: list[ContactForce]
    joint_forces: np.ndarray
    residual: float
    held: bool
    reason: str
    redundant: bool


def jacobian(robot: RobotModel, q: np.ndarray, contacts: list[Contact]) -> np.ndarray:
    """The stacked Jacobians of the contacts (3 or 6 rows each), world axes at the frame."""
    import pinocchio as pin

    rows = [np.asarray(pin.computeFrameJacobian(
        robot.model, robot.data, q, robot.frame_id(c.frame, "--contact"),
        pin.LOCAL_WORLD_ALIGNED)).reshape(6, robot.model.nv)[:c.size] for c in contacts]
    return np.vstack(rows) if rows else np.zeros((0, robot.model.nv))


def up_direction(robot: RobotModel) -> np.ndarray:
    """The unit vector against gravity (world z when there is none): normal forces are
    measured along it."""
    gravity = np.asarray(robot.model.gravity.linear, dtype=float)
    norm = float(np.linalg.norm(gravity))
    return -gravity / norm if norm > 0 else np.array([0.0, 0.0, 1.0])


def balance(robot: RobotModel, q: np.ndarray, tau_full: np.ndarray,
            contacts: list[Contact]) -> Balance:
    """The minimum-norm contact forces that balance the base, and what is left.

    Args:
        robot: a floating-base model.
        q: Pinocchio's configuration.
        tau_full: the generalized forces the motion needs (rnea, plus friction and wrenches).
        contacts: where the environment touches the robot.
    """
    if not robot.floating:
        raise OptionError("--contact needs a floating base: with a fixed base the world "
                         "already carries the robot", "add --base floating")
    J = jacobian(robot, q, contacts)
    A, b = J[:, :6].T, tau_full[:6]
    f = np.linalg.lstsq(A, b, rcond=1e-12)[0]
    scale = max(1.0, float(np.linalg.norm(b)))
    residual = float(np.linalg.norm(A @ f - b)) / scale
    redundant = np.linalg.matrix_rank(A, tol=1e-10 * max(1.0, float(np.abs(A).max()))) < len(f)
    remaining = tau_full - J.T @ f
    forces = _reports(robot, q, contacts, f)
    held, reason = residual <= BALANCE, ""
    if not held:
        left = A @ f - b
        reason = (f"no contact forces balance the base (a force of "
                  f"{np.linalg.norm(left[:3]):.3g} N and a moment of "
                  f"{np.linalg.norm(left[3:]):.3g} N·m are left over, base axes): the robot "
                  "would tip or fall")
    elif any(c.pulls for c in forces):
        pulling = ", ".join(c.contact.frame for c in forces if c.pulls)
        held = _push_only(A, b, contacts, up_direction(robot))
        reason = (f"the minimum-norm forces pull at {pulling}, though push-only forces exist"
                  if held else f"balance needs pulling at {pulling}: no push-only forces hold "
                  "this pose")
    return Balance(forces, remaining, residual, held, reason, bool(redundant))


def _reports(robot: RobotModel, q: np.ndarray, contacts: list[Contact],
             f: np.ndarray) -> list[ContactForce]:
    import pinocchio as pin

    pin.framesForwardKinematics(robot.model, robot.data, q)
    up = up_direction(robot)
    reports, start = [], 0
    for contact in contacts:
        force = f[start:start + 3]
        moment = f[start + 3:start + 6] if contact.kind == "6d" else None
        start += contact.size
        normal = float(up @ force)
        tangential = float(np.linalg.norm(force - normal * up))
        ratio = tangential / normal if normal > 1e-12 * max(1.0, float(np.abs(f).max())) \
            else float("inf")
        cop = None
        if moment is not None:
            axes = robot.data.oMf[robot.frame_id(contact.frame, "--contact")].rotation
            local_f, local_m = axes.T @ force, axes.T @ moment
            if abs(local_f[2]) > 1e-12:
                cop = np.array([-local_m[1] / local_f[2], local_m[0] / local_f[2]])
        reports.append(ContactForce(contact, force, moment, normal, ratio, cop))
    return reports


def _push_only(A: np.ndarray, b: np.ndarray, contacts: list[Contact], up: np.ndarray) -> bool:
    """Whether some forces with every normal component ≥ 0 balance the base (an LP)."""
    from scipy.optimize import linprog

    rows, start = [], 0
    for contact in contacts:
        row = np.zeros(A.shape[1])
        row[start:start + 3] = -up
        rows.append(row)
        start += contact.size
    result = linprog(np.zeros(A.shape[1]), A_ub=np.array(rows), b_ub=np.zeros(len(rows)),
                     A_eq=A, b_eq=b, bounds=[(None, None)] * A.shape[1], method="highs")
    return bool(result.status == 0)


def constrained_forward(robot: RobotModel, q: np.ndarray, v: np.ndarray, tau: np.ndarray,
                        contacts: list[Contact]) -> tuple[np.ndarray, np.ndarray, bool]:
    """q̈ (Pinocchio's) and the contact forces on the robot for applied forces `tau`.

    Pinocchio's constraintDynamics with rigid contacts anchored where the frames are (the
    contacts must not move: J q̇ = 0); redundant contacts are solved by its proximal
    iterations, which converge to the minimum-norm forces.

    Returns:
        q̈ (nv), the stacked forces (world axes), and whether the contacts were redundant.

    Raises:
        ModelError: a result that is not finite.
    """
    import pinocchio as pin

    model = robot.model
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    constraints = [_constraint(robot, data, c) for c in contacts]
    datas = [c.createData() for c in constraints]
    J = jacobian(robot, q, contacts)
    redundant = np.linalg.matrix_rank(J, tol=1e-10 * max(1.0, float(np.abs(J).max()))) < len(J)
    settings = (pin.ProximalSettings(1e-12, 1e-3, 500) if redundant
                else pin.ProximalSettings(1e-14, 0.0, 1))
    pin.initConstraintDynamics(model, data, constraints, datas)
    a = np.array(pin.constraintDynamics(model, data, q, v, tau, constraints, datas, settings))
    forces = np.array(data.lambda_c)
    if not (np.isfinite(a).all() and np.isfinite(forces).all()):
        raise ModelError(f"{robot.description.path}: the constrained dynamics are not finite: "
                         "the mass matrix is singular or the contacts conflict")
    return a, forces, bool(redundant)


def _constraint(robot: RobotModel, data: Any, contact: Contact) -> Any:
    import pinocchio as pin

    index = robot.frame_id(contact.frame, "--contact")
    frame = robot.model.frames[index]
    kind = pin.ContactType.CONTACT_3D if contact.kind == "point" else pin.ContactType.CONTACT_6D
    return pin.RigidConstraintModel(kind, robot.model, frame.parentJoint, frame.placement, 0,
                                    data.oMf[index], pin.LOCAL_WORLD_ALIGNED)
