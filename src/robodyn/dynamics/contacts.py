"""Contacts: the forces feet, wheels or a hand on a wall must carry for a floating robot.

A contact force here is what the environment applies to the robot, in world axes, at the
contact frame's origin (a 6d contact adds a moment about it). The whole body balances
when Pinocchio's generalized forces τ_full = rnea(q, q̇, q̈) are Sᵀ τ + Σ J_cᵀ f_c: the
six base rows, J_c,baseᵀ f = τ_base, fix the contact forces (their minimum-norm solution
by an SVD least squares: rotation invariant, exactly frictionless on coplanar feet, and
what Pinocchio's constrained dynamics returns for redundant contacts); the joint rows
then give τ.

Friction is judged about each contact's normal, the ground's (world +z unless the contact
says otherwise: FRAME@NX,NY,NZ in world axes, or FRAME@frame for the frame's own z axis),
never about −g: under tilted gravity the ground still pushes along its own normal. A pose
is held when some distribution balances the base with every force inside its friction
cone |f_t| ≤ μ f_n: an LP over the cones linearised by an inscribed pyramid of `FACETS`
faces (so a distribution it finds is inside the true cone; it misses only those within
1 − cos(π/FACETS) ≈ 0.12 % of the cone's edge). The minimum-norm forces are what is
reported, and they may lie outside a cone while others hold the pose. Where the forces
are not unique, bisection over μ gives the least μ for which a distribution exists, and
two LPs per joint the range of its torque over the valid distributions. A 6d contact's
force is in its cone; its moment is not bounded (the sole's size is not known). Forward
dynamics with contacts is Pinocchio's constraintDynamics.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin

from robodyn.errors import InputError, ModelError, OptionError
from robodyn.model import RobotModel, symmetric

if TYPE_CHECKING:
    from scipy.optimize import OptimizeResult

KINDS = ("point", "6d")
BALANCE = 1e-9  # relative residual of the base rows above which nothing balances the base
FACETS = 64  # faces of the pyramid inscribed in each friction cone
UP = (0.0, 0.0, 1.0)  # the ground's normal unless a contact gives its own (world axes)
LARGEST_MU = 1e6  # a pose needing more friction than this is not held by friction
#: Pinocchio's proximal parameter for redundant contacts: small, so that its iterations
#: hold the frames still (J q̈ = −J̇ q̇) even where the contacts' rank changes along the
#: motion; 1e-3 left a quadruped's feet on the README's stance drifting 7e-5 m in 0.3 s
#: whatever the step.
REDUNDANT_MU = 1e-9
MOTION = 1e-9  # a contact frame moving faster than this (relative) violates the contact


@dataclass(frozen=True)
class Contact:
    """A frame in contact with the environment: "point" (a force) or "6d" (and a moment).

    Attributes:
        frame, kind: the frame and "point" or "6d".
        normal: the ground's normal at the contact, world axes (unit); "frame": the
            frame's own z axis; None: world +z.
    """

    frame: str
    kind: str = "point"
    normal: tuple[float, float, float] | str | None = None

    @property
    def size(self) -> int:
        return 3 if self.kind == "point" else 6

    @property
    def text(self) -> str:
        """FRAME:KIND, then @frame or @NX,NY,NZ when the contact names its normal."""
        if self.normal is None:
            return f"{self.frame}:{self.kind}"
        if isinstance(self.normal, str):
            return f"{self.frame}:{self.kind}@{self.normal}"
        return f"{self.frame}:{self.kind}@" + ",".join(f"{v:.6g}" for v in self.normal)

    @staticmethod
    def parse(text: str) -> Contact:
        """FRAME, FRAME:point or FRAME:6d, each optionally @NX,NY,NZ (the ground's normal,
        world axes) or @frame (the frame's z axis)."""
        body, at, normal_text = text.rpartition("@") if "@" in text else (text, "", "")
        frame, _, kind = body.rpartition(":") if ":" in body else (body, "", "point")
        if kind not in KINDS:
            raise InputError(f"--contact {text}: the kind '{kind}' is neither point nor 6d",
                             "write FRAME, FRAME:point or FRAME:6d (then @NX,NY,NZ or "
                             "@frame for the ground's normal)")
        return Contact(frame, kind, parse_normal(normal_text, f"--contact {text}")
                       if at else None)


def parse_normal(text: str, what: str) -> tuple[float, float, float] | str:
    """A contact's normal from "frame" or "NX,NY,NZ" (commas or spaces), made unit; `what`
    is where it came from ("--contact FOOT@0,0,1", "--contact-normal"), for messages."""
    if text.strip().lower() == "frame":
        return "frame"
    parts = text.replace(",", " ").split()
    try:
        values = np.array([float(part) for part in parts])
    except ValueError:
        values = np.zeros(0)
    size = float(np.linalg.norm(values)) if len(values) == 3 else 0.0
    if not (np.isfinite(size) and size > 0):
        raise InputError(f"{what}: the normal '{text}' is not 3 finite numbers "
                         "with a length", "write FRAME@0,0,1 (world axes) or FRAME@frame")
    unit = values / size
    return (float(unit[0]), float(unit[1]), float(unit[2]))


@dataclass(frozen=True)
class ContactForce:
    """What the environment applies to the robot at one contact, world axes.

    Attributes:
        contact: the contact.
        force: [N]; moment: [N·m] about the frame origin (6d only, else None).
        normal_force: along the ground's normal (`normal`) [N].
        friction_ratio: |f_t| / f_n (inf when f_n ≤ 0; 0 when `unloaded`: no force needs
            no friction, and 0 ≤ μ·0 is inside every cone).
        cop: a 6d contact's centre of pressure in its frame's x, y [m], or None.
        normal: the ground's unit normal, world axes.
        unloaded: the contact carries nothing (force and moment 0 to 1e-12 of the
            largest, as in zero gravity): neither pulling nor slipping.
    """

    contact: Contact
    force: np.ndarray
    moment: np.ndarray | None
    normal_force: float
    friction_ratio: float
    cop: np.ndarray | None
    normal: np.ndarray
    unloaded: bool = False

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
        held: whether some distribution balances the base with every force inside its
            friction cone at `friction_coefficient` (not only the minimum-norm one).
        reason: why not, or why the minimum-norm forces are not such a distribution; "".
        redundant: whether the contact forces are not unique (minimum norm chosen).
        friction_coefficient: μ the cones were judged at.
        least_friction: the smallest μ for which a distribution exists (inf: none, at any
            μ; None: not computed).
        torque_range: per user joint, the least and largest torque over the distributions
            inside the cones at μ [N·m] or [N] (shape (n, 2); ±inf where unbounded), or
            None (not held, not redundant, or not computed).
    """

    forces: list[ContactForce]
    joint_forces: np.ndarray
    residual: float
    held: bool
    reason: str
    redundant: bool
    friction_coefficient: float = 0.5
    least_friction: float | None = None
    torque_range: np.ndarray | None = None


def jacobian(robot: RobotModel, q: np.ndarray, contacts: list[Contact]) -> np.ndarray:
    """The stacked Jacobians of the contacts (3 or 6 rows each), world axes at the frame."""
    rows = [np.asarray(pin.computeFrameJacobian(
        robot.model, robot.data, q, robot.frame_id(c.frame, "--contact"),
        pin.LOCAL_WORLD_ALIGNED)).reshape(6, robot.model.nv)[:c.size] for c in contacts]
    return np.vstack(rows) if rows else np.zeros((0, robot.model.nv))


def normals(robot: RobotModel, q: np.ndarray, contacts: list[Contact]) -> list[np.ndarray]:
    """Each contact's ground normal, world axes (unit): its own, its frame's z axis at q,
    or world +z."""
    if any(c.normal == "frame" for c in contacts):
        pin.framesForwardKinematics(robot.model, robot.data, q)
    result = []
    for contact in contacts:
        if contact.normal == "frame":
            axes = robot.data.oMf[robot.frame_id(contact.frame, "--contact")].rotation
            result.append(np.array(axes[:, 2], dtype=float))
        else:
            result.append(np.array(contact.normal if contact.normal is not None else UP,
                                   dtype=float))
    return result


def balance(robot: RobotModel, q: np.ndarray, tau_full: np.ndarray,
            contacts: list[Contact], friction_coefficient: float = 0.5,
            detail: bool = True) -> Balance:
    """The minimum-norm contact forces that balance the base, what is left, and whether
    some distribution inside the friction cones holds the pose.

    Args:
        robot: a floating-base model.
        q: Pinocchio's configuration.
        tau_full: the generalized forces the motion needs (rnea, plus friction and wrenches).
        contacts: where the environment touches the robot.
        friction_coefficient: μ of every contact.
        detail: also the least μ and, for redundant contacts, the joint-torque ranges
            (some 2 + 2n small LPs); False (a run's rows): held or not only.
    """
    if not robot.floating:
        raise OptionError("--contact needs a floating base: with a fixed base the world "
                         "already carries the robot", "add --base floating")
    J = jacobian(robot, q, contacts)
    A, b = J[:, :6].T, tau_full[:6]
    f = np.linalg.lstsq(A, b, rcond=1e-12)[0]
    scale = max(1.0, float(np.linalg.norm(b)))
    residual = float(np.linalg.norm(A @ f - b)) / scale
    redundant = bool(np.linalg.matrix_rank(
        A, tol=1e-10 * max(1.0, float(np.abs(A).max()))) < len(f))
    remaining = tau_full - J.T @ f
    axes = normals(robot, q, contacts)
    forces = _reports(robot, q, contacts, f, axes)
    mu = float(friction_coefficient)
    if residual > BALANCE:
        left = A @ f - b
        reason = (f"no contact forces balance the base (a force of "
                  f"{np.linalg.norm(left[:3]):.3g} N and a moment of "
                  f"{np.linalg.norm(left[3:]):.3g} N·m are left over, base axes): the robot "
                  "would tip or fall")
        return Balance(forces, remaining, residual, False, reason, redundant, mu,
                       float("inf") if detail else None, None)
    cones = Cones(A, b, contacts, axes)
    inside = _inside(forces, mu)
    held = inside or cones.feasible(mu) is not None
    least = cones.least_friction() if detail else None
    if least is not None and not any(c.pulls for c in forces):  # an exact, achievable μ
        least = min(least, max((c.friction_ratio for c in forces), default=0.0))
    ranges = None
    if detail and held and redundant:
        ranges = cones.torque_ranges(robot, J, tau_full, mu)
    return Balance(forces, remaining, residual, held, _reason(forces, mu, held, least),
                   redundant, mu, least, ranges)


def _inside(forces: list[ContactForce], mu: float) -> bool:
    """Whether every force pushes and is inside its cone at μ."""
    return all(not c.pulls and c.friction_ratio <= mu for c in forces)


def _reason(forces: list[ContactForce], mu: float, held: bool, least: float | None) -> str:
    """Why the pose is not held, or why the minimum-norm forces do not show it is; ""."""
    pulling = [c.contact.frame for c in forces if c.pulls]
    slipping = [c.contact.frame for c in forces if not c.pulls and c.friction_ratio > mu]
    if held:
        if not pulling and not slipping:
            return ""
        parts = ([f"pull at {', '.join(pulling)}"] if pulling else []) + (
            [f"slip at {', '.join(slipping)}"] if slipping else [])
        return (f"the minimum-norm forces {' and '.join(parts)}, though forces inside every "
                f"friction cone (μ = {mu:g}) exist")
    if least is None:
        return (f"no push-only forces inside the friction cones (μ = {mu:g}) hold this "
                "pose: a contact would slip or must pull")
    if np.isfinite(least):
        return (f"no forces inside the friction cones (μ = {mu:g}) hold this pose: it needs "
                f"μ ≥ {least:.4g}, or a contact slips")
    where = f" at {', '.join(pulling)}" if pulling else ""
    return f"balance needs pulling{where}: no push-only forces hold this pose"


def _reports(robot: RobotModel, q: np.ndarray, contacts: list[Contact],
             f: np.ndarray, axes: list[np.ndarray]) -> list[ContactForce]:
    pin.framesForwardKinematics(robot.model, robot.data, q)
    reports, start = [], 0
    tiny = 1e-12 * max(1.0, float(np.abs(f).max()))  # [N], [N·m]: 0 beside the largest
    for contact, up in zip(contacts, axes, strict=True):
        force = f[start:start + 3]
        moment = f[start + 3:start + 6] if contact.kind == "6d" else None
        unloaded = float(np.abs(f[start:start + contact.size]).max()) <= tiny
        start += contact.size
        normal = float(up @ force)
        tangential = float(np.linalg.norm(force - normal * up))
        # 0/0 is no load, not a pull: an unloaded contact needs no friction
        ratio = 0.0 if unloaded else tangential / normal if normal > tiny else float("inf")
        cop = None
        if moment is not None:
            frame_axes = robot.data.oMf[robot.frame_id(contact.frame, "--contact")].rotation
            local_f, local_m = frame_axes.T @ force, frame_axes.T @ moment
            if abs(local_f[2]) > 1e-12:
                cop = np.array([-local_m[1] / local_f[2], local_m[0] / local_f[2]])
        reports.append(ContactForce(contact, force, moment, normal, ratio, cop, up, unloaded))
    return reports


class Cones:
    """The distributions f with A f = b (the base's balance) and every contact's force in
    its friction cone, linearised: d_k·f_t ≤ μ f_n for the pyramid inscribed in the cone
    (`FACETS` faces, each d_k a unit tangent, f_n = n·f).

    Args:
        A, b: the base rows (6 × m) and the generalized force they must carry.
        contacts: the contacts (their sizes lay out f); axes: their normals, world axes.
    """

    def __init__(self, A: np.ndarray, b: np.ndarray, contacts: list[Contact],
                 axes: list[np.ndarray]) -> None:
        self.A, self.b = A, b
        angles = (2 * np.arange(FACETS) + 1) * np.pi / FACETS
        tangents, normal_rows, start = [], [], 0
        for contact, n in zip(contacts, axes, strict=True):
            t1 = np.cross(n, [1.0, 0.0, 0.0] if abs(n[0]) < 0.9 else [0.0, 1.0, 0.0])
            t1 /= np.linalg.norm(t1)
            t2 = np.cross(n, t1)
            block = np.zeros((FACETS, A.shape[1]))
            block[:, start:start + 3] = np.outer(np.cos(angles), t1) + np.outer(np.sin(angles),
                                                                                  t2)
            row = np.zeros((FACETS, A.shape[1]))
            row[:, start:start + 3] = np.cos(np.pi / FACETS) * n
            tangents.append(block)
            normal_rows.append(row)
            start += contact.size
        self.tangent = np.vstack(tangents)  # d_k·f_t, one row per face
        self.normal = np.vstack(normal_rows)  # cos(π/K) n·f, the faces' apothem per μ
        self.push = np.vstack([row[:1] for row in normal_rows])  # n·f of each contact

    def _solve(self, cost: np.ndarray, mu: float) -> OptimizeResult:
        from scipy.optimize import linprog

        upper = np.vstack([self.tangent - mu * self.normal, -self.push])
        return linprog(cost, A_ub=upper, b_ub=np.zeros(len(upper)), A_eq=self.A,
                       b_eq=self.b, bounds=[(None, None)] * self.A.shape[1], method="highs")

    def feasible(self, mu: float) -> np.ndarray | None:
        """A distribution inside every cone at μ, or None."""
        result = self._solve(np.zeros(self.A.shape[1]), mu)
        return np.asarray(result.x) if result.status == 0 else None

    def least_friction(self) -> float:
        """The smallest μ (to 1e-6 relative) at which a distribution exists; inf if none
        up to `LARGEST_MU`."""
        high = 1.0
        while self.feasible(high) is None:
            high *= 10
            if high > LARGEST_MU:
                return float("inf")
        low = 0.0
        if self.feasible(low) is not None:
            return 0.0
        while high - low > 1e-6 * high:
            middle = 0.5 * (low + high)
            low, high = (low, middle) if self.feasible(middle) is not None else (middle, high)
        return high

    def torque_ranges(self, robot: RobotModel, J: np.ndarray, tau_full: np.ndarray,
                      mu: float) -> np.ndarray:
        """Per user joint, the least and largest τ = (τ_full − Jᵀ f)_joint over the
        distributions inside the cones at μ (±inf where unbounded)."""
        base = robot.reduce(tau_full)
        columns = np.column_stack([robot.reduce(J.T[:, k]) for k in range(J.shape[0])])
        ranges = np.empty((len(base), 2))
        for j in range(len(base)):
            for side, sign in ((0, -1.0), (1, 1.0)):  # τ_j = base_j − c·f: max c·f, min
                result = self._solve(sign * columns[j], mu)
                ranges[j, side] = (base[j] - sign * float(result.fun) if result.status == 0
                                   else (-np.inf, np.inf)[side])
        return ranges


@dataclass(frozen=True)
class ContactMotion:
    """How a contact frame moves in the state given (a held contact does not).

    Attributes:
        contact: the contact.
        velocity: J q̇, the frame origin's velocity [m/s] (and angular [rad/s] for 6d),
            world axes.
        acceleration: J q̈ + J̇ q̇, its classical acceleration [m/s²] (and angular
            [rad/s²] for 6d), world axes.
        violated: whether either is above the tolerance (`MOTION`, relative to the state).
    """

    contact: Contact
    velocity: np.ndarray
    acceleration: np.ndarray
    violated: bool


def contact_motion(robot: RobotModel, q: np.ndarray, v: np.ndarray, a: np.ndarray,
                   contacts: list[Contact], data: pin.Data | None = None) -> list[ContactMotion]:
    """Each contact frame's velocity and acceleration under Pinocchio's (q, q̇, q̈).

    The tolerances: 1e-9·max(1, |q̇|∞) for velocities, 1e-9·max(1, |q̈|∞, |q̇|∞², |g|) for
    accelerations (rounding of a state that keeps the contacts still is far below).
    `data`: Pinocchio's data to work in (default a new one).
    """
    model = robot.model
    data = model.createData() if data is None else data
    pin.forwardKinematics(model, data, q, v, a)
    pin.updateFramePlacements(model, data)
    speed = float(np.abs(v).max(initial=0.0))
    v_tol = MOTION * max(1.0, speed)
    a_tol = MOTION * max(1.0, float(np.abs(a).max(initial=0.0)), speed**2,
                         float(np.linalg.norm(model.gravity.linear)))
    result = []
    for contact in contacts:
        frame = robot.frame_id(contact.frame, "--contact")
        twist = pin.getFrameVelocity(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
        accel = pin.getFrameClassicalAcceleration(model, data, frame, pin.LOCAL_WORLD_ALIGNED)
        size = contact.size
        velocity = np.array(twist.vector)[:size]
        acceleration = np.array(accel.vector)[:size]
        violated = bool(np.abs(velocity).max() > v_tol or np.abs(acceleration).max() > a_tol)
        result.append(ContactMotion(contact, velocity, acceleration, violated))
    return result


def constrained_forward(robot: RobotModel, q: np.ndarray, v: np.ndarray, tau: np.ndarray,
                        contacts: list[Contact]) -> tuple[np.ndarray, np.ndarray, bool]:
    """q̈ (Pinocchio's) and the contact forces on the robot for applied forces `tau`.

    Pinocchio's constraintDynamics with rigid contacts anchored where the frames are (the
    contacts must not move: J q̇ = 0); for redundant contacts q̈ comes from its proximal
    iterations (μ = `REDUNDANT_MU`) and the forces are the minimum-norm solution of
    Jᵀ λ = M q̈ + h − τ.

    Returns:
        q̈ (nv), the stacked forces (world axes), and whether the contacts were redundant.

    Raises:
        ModelError: a result that is not finite.
    """
    model = robot.model
    data = model.createData()
    pin.framesForwardKinematics(model, data, q)
    constraints = [_constraint(robot, data, c) for c in contacts]
    datas = [c.createData() for c in constraints]
    J = jacobian(robot, q, contacts)
    redundant = np.linalg.matrix_rank(J, tol=1e-10 * max(1.0, float(np.abs(J).max()))) < len(J)
    settings = (pin.ProximalSettings(1e-12, REDUNDANT_MU, 500) if redundant
                else pin.ProximalSettings(1e-14, 0.0, 1))
    pin.initConstraintDynamics(model, data, constraints, datas)
    a = np.array(pin.constraintDynamics(model, data, q, v, tau, constraints, datas, settings))
    forces = np.array(data.lambda_c)
    if redundant and np.isfinite(a).all():
        # The proximal iterations' forces carry what they did not converge (and, where
        # the redundant contacts' J̇ q̇ leaves J's range, grow with each iteration): the
        # forces are the minimum-norm solution of Jᵀ λ = M q̈ + h − τ of the q̈ found.
        M = symmetric(pin.crba(model, data, q))
        h = np.array(pin.nonLinearEffects(model, data, q, v))
        forces = np.linalg.lstsq(J.T, M @ a + h - tau, rcond=1e-12)[0]
    if not (np.isfinite(a).all() and np.isfinite(forces).all()):
        raise ModelError(f"{robot.description.path}: the constrained dynamics are not finite: "
                         "the mass matrix is singular or the contacts conflict")
    if redundant:
        _require_consistent(robot, q, v, a, contacts)
    return a, forces, bool(redundant)


def _require_consistent(robot: RobotModel, q: np.ndarray, v: np.ndarray, a: np.ndarray,
                        contacts: list[Contact]) -> None:
    """Refuse redundant contacts whose constraints J q̈ + J̇ q̇ = 0 have no solution.

    Dependent contacts (four feet on legs that cannot move sideways) are consistent at
    rest, but a state that moves them relative to each other (a yawing trunk) asks for
    accelerations no q̈ gives; the proximal solver then returns the least-squares q̈ and
    forces that grow with its iterations (10⁴ N), not minimum-norm ones. The residual is
    each contact's acceleration in Pinocchio's constraint (a point's classical one, a 6d
    frame's spatial one, world axes), against `MOTION` relative to the state as in
    `contact_motion`; a consistent solve leaves ~1e-14.

    Raises:
        ModelError: the residual is above that tolerance.
    """
    model = robot.model
    data = model.createData()
    pin.forwardKinematics(model, data, q, v, a)
    scale = max(1.0, float(np.abs(a).max()), float(np.abs(v).max()) ** 2,
                float(np.linalg.norm(model.gravity.linear)))
    worst, names = 0.0, []
    for contact in contacts:
        frame = robot.frame_id(contact.frame, "--contact")
        if contact.kind == "point":
            residual = pin.getFrameClassicalAcceleration(model, data, frame,
                                                         pin.LOCAL_WORLD_ALIGNED).linear
        else:
            residual = pin.getFrameAcceleration(model, data, frame,
                                                pin.LOCAL_WORLD_ALIGNED).vector
        size = float(np.abs(residual).max())
        if size > MOTION * scale:
            names.append(contact.frame)
            worst = max(worst, size)
    if names:
        raise ModelError(
            f"{robot.description.path}: the contacts {', '.join(names)} conflict: they are "
            "redundant, and this state's velocities move them relative to each other so "
            f"that no q̈ keeps them all held (J q̈ + J̇ q̇ is {worst:.3g} m/s² from 0, world "
            "axes)", "start the contacts at rest (J q̇ = 0: a base twist and joint "
            "velocities that leave the feet still), or hold fewer frames")


def _constraint(robot: RobotModel, data: pin.Data, contact: Contact
                ) -> pin.RigidConstraintModel:
    index = robot.frame_id(contact.frame, "--contact")
    frame = robot.model.frames[index]
    kind = pin.ContactType.CONTACT_3D if contact.kind == "point" else pin.ContactType.CONTACT_6D
    return pin.RigidConstraintModel(kind, robot.model, frame.parentJoint, frame.placement, 0,
                                    data.oMf[index], pin.LOCAL_WORLD_ALIGNED)
