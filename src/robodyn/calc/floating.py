"""The API's view of a floating base and its contacts: parsing their inputs, describing
their results (JSON-ready, SI, world axes).

A contact force is what the environment applies to the robot (world axes, at the contact
frame); the base wrench is what the environment must still apply to the base (world axes,
about its origin), zero when the contacts hold the robot.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, NamedTuple

import numpy as np
import pinocchio as pin

from robodyn.dynamics.base import BaseState, configuration, full_velocity, pose_from, world_wrench
from robodyn.dynamics.contacts import Contact, balance, contact_motion
from robodyn.errors import InputError, OptionError
from robodyn.model import RobotModel
from robodyn.values import units
from robodyn.values.coerce import Value, as_vector
from robodyn.values.vectors import parse_items

if TYPE_CHECKING:
    from robodyn.dynamics.contacts import Balance, ContactForce, ContactMotion
    from robodyn.dynamics.wrench import Wrench


def floating_inputs(robot: RobotModel, pose: Value | None = None, twist: Value | None = None,
                    acceleration: Value | None = None,
                    contacts: Sequence[str] | str | None = None,
                    *, refuse_fixed: bool = True) -> tuple[BaseState | None, list[Contact]]:
    """`base_state` and `contact_list` of the API's values, in that order.

    Args:
        refuse_fixed: False: a fixed base's contacts are parsed, not refused (forward
            dynamics refuses them itself, naming them).
    """
    base = base_state(robot, pose, twist, acceleration)
    if robot.floating or not contacts or refuse_fixed:
        return base, contact_list(robot, contacts)
    return base, [c if isinstance(c, Contact) else Contact.parse(c) for c in _listed(contacts)]


def _listed(contacts: Sequence[str | Contact] | str | Contact) -> Sequence[str | Contact]:
    """One contact ("FL_foot", a Contact) as a list of it; a list as it is (a string is
    a sequence of letters, never meant as contacts "F", "L" …)."""
    return [contacts] if isinstance(contacts, str | Contact) else contacts


def base_state(robot: RobotModel, pose: Value | None = None, twist: Value | None = None,
               acceleration: Value | None = None) -> BaseState | None:
    """The floating base's state from the API's values (None for a fixed base).

    Args:
        pose: "x y z roll pitch yaw" (lengths and angles with units) or 7 values x y z qx
            qy qz qw; default the origin, unrotated.
        twist: "vx vy vz wx wy wz", world axes [m/s, rad/s].
        acceleration: "ax ay az αx αy αz", world axes [m/s², rad/s²].

    Raises:
        InputError: base values given for a fixed base, or values of the wrong kind.
    """
    if not robot.floating:
        given = [name for name, value in (("--base-pose", pose), ("--base-twist", twist),
                                          ("--base-acc", acceleration)) if value is not None]
        if given:
            raise OptionError(f"{given[0]} needs a floating base", "add --base floating")
        return None
    state = BaseState.at_rest()
    return BaseState(
        state.pose if pose is None else pose_from(_pose_values(pose)),
        state.twist if twist is None else _mixed(twist, units.VELOCITY,
                                                 units.ANGULAR_VELOCITY, "--base-twist"),
        state.acceleration if acceleration is None else _mixed(
            acceleration, units.ACCELERATION, units.ANGULAR_ACCELERATION, "--base-acc"))


def _pose_values(value: Value) -> np.ndarray:
    """6 values (3 lengths, 3 angles) or 7 (3 lengths, a quaternion) in SI."""
    if not isinstance(value, str):
        return as_vector(value, units.NUMBER, "--base-pose")
    items = parse_items(value, "--base-pose")
    if len(items) not in (6, 7):
        raise InputError(f"--base-pose: expected 6 values (x y z roll pitch yaw) or 7 "
                         f"(x y z qx qy qz qw), got {len(items)}")
    kinds = [units.LENGTH] * 3 + ([units.ANGLE] * 3 if len(items) == 6 else [units.NUMBER] * 4)
    return np.array([item.to_si(kind, f"--base-pose entry {i + 1}")
                     for i, (item, kind) in enumerate(zip(items, kinds, strict=True))])


def _mixed(value: Value, linear: units.Kind, angular: units.Kind, what: str) -> np.ndarray:
    """6 values: 3 of a linear kind, then 3 of an angular kind."""
    if not isinstance(value, str):
        return as_vector(value, units.NUMBER, what, 6)
    items = parse_items(value, what)
    if len(items) != 6:
        raise InputError(f"{what}: expected 6 values (3 linear, 3 angular), got {len(items)}")
    kinds = [linear] * 3 + [angular] * 3
    return np.array([item.to_si(kind, f"{what} entry {i + 1}")
                     for i, (item, kind) in enumerate(zip(items, kinds, strict=True))])


def contact_list(robot: RobotModel, contacts: Sequence[str | Contact] | str | Contact | None
                 ) -> list[Contact]:
    """Contacts from "FRAME", "FRAME:point", "FRAME:6d" or Contact values (or one of
    them alone), checked."""
    if not contacts:
        return []
    if not robot.floating:
        raise OptionError("--contact needs a floating base: with a fixed base the world "
                         "already carries the robot", "add --base floating")
    parsed = [c if isinstance(c, Contact) else Contact.parse(c) for c in _listed(contacts)]
    seen = set()
    for contact in parsed:
        robot.frame_id(contact.frame, "--contact")
        if contact.frame in seen:
            raise InputError(f"--contact: frame '{contact.frame}' is given twice")
        seen.add(contact.frame)
    return parsed


def _vector(values: np.ndarray | None) -> list[float] | None:
    return None if values is None else [float(v) for v in values]


def contact_record(force: ContactForce, friction_coefficient: float) -> dict[str, object]:
    """One contact's JSON: frame, kind, the ground's normal, force (and moment), normal
    force, friction ratio (of the minimum-norm force; null when it pulls, or when it is
    "unloaded", carrying nothing: 0/0; "slips": that force is outside the cone, which
    another distribution may avoid: see "held")."""
    ratio = force.friction_ratio
    record: dict[str, object] = {
        "frame": force.contact.frame, "kind": force.contact.kind,
        "normal": _vector(force.normal),
        "force": _vector(force.force),
        "normal_force": force.normal_force,
        "friction_ratio": ratio if np.isfinite(ratio) and not force.unloaded else None,
        "unloaded": force.unloaded,
        "slips": bool(not force.unloaded and not ratio <= friction_coefficient),
    }
    if force.moment is not None:
        record["moment"] = _vector(force.moment)
        record["cop"] = _vector(force.cop)
    return record


def describe(robot: RobotModel, result_info: dict[str, object], q: np.ndarray,
             base_wrench: np.ndarray | None, balance: Balance | None,
             friction_coefficient: float,
             motion: list[ContactMotion] | None = None) -> list[str]:
    """Put the base, contacts and totals into a result's info; return its warnings."""
    warnings: list[str] = []
    if not robot.floating:
        return warnings
    result_info["total_mass"] = float(pin.computeTotalMass(robot.model))
    result_info["com"] = _vector(pin.centerOfMass(robot.model, robot.data, q))
    result_info["base"] = {"frame": robot.base_frame, "axes": "world",
                           "point": "base origin", "wrench": _vector(base_wrench)}
    if balance is None:
        return warnings
    result_info["contacts"] = [contact_record(f, friction_coefficient) for f in balance.forces]
    result_info["held"] = balance.held
    result_info["friction_coefficient"] = friction_coefficient
    least = balance.least_friction
    if least is not None:
        result_info["least_friction_coefficient"] = least if np.isfinite(least) else None
    if balance.torque_range is not None:
        result_info["torque_range"] = {
            "over": "the contact forces inside every friction cone at friction_coefficient",
            "joints": {name: [_finite(low), _finite(high)] for name, (low, high)
                       in zip(robot.names, balance.torque_range, strict=True)}}
    warnings += _gravity_off_the_ground(robot, balance)
    if balance.reason:
        result_info["reason"] = balance.reason
        warnings.append(f"the pose is {'held, but ' if balance.held else 'not held: '}"
                        f"{balance.reason}")
    if motion is not None:
        warnings += _motion(result_info, motion)
    return warnings


def _gravity_off_the_ground(robot: RobotModel, balance: Balance) -> list[str]:
    """A warning when gravity is more than 45° from a contact's −normal: the ground is
    likely not the default world z = const (a y-up world, a wall not named)."""
    gravity = np.asarray(robot.model.gravity.linear, dtype=float)
    size = float(np.linalg.norm(gravity))
    if size == 0:
        return []
    off = [f.contact.frame for f in balance.forces if float(-gravity @ f.normal) < size
           * np.cos(np.pi / 4)]
    if not off:
        return []
    return [f"gravity ({' '.join(f'{v:g}' for v in gravity)} m/s²) is more than 45° from the "
            f"ground's normal at {', '.join(off)}: friction is judged about that normal "
            "(world +z unless given); if the ground is another plane, give --contact-normal "
            "or FRAME@NX,NY,NZ"]


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None


def _motion(result_info: dict[str, object], motion: list[ContactMotion]) -> list[str]:
    """The contact frames' velocities and accelerations into info; a warning for each
    contact that the state moves."""
    records, warnings = [], []
    for item in motion:
        record: dict[str, object] = {"frame": item.contact.frame,
                                  "velocity": _vector(item.velocity[:3]),
                                  "acceleration": _vector(item.acceleration[:3]),
                                  "violated": item.violated}
        if item.contact.kind == "6d":
            record["angular_velocity"] = _vector(item.velocity[3:])
            record["angular_acceleration"] = _vector(item.acceleration[3:])
        records.append(record)
        if item.violated:
            speed = float(np.linalg.norm(item.velocity[:3]))
            accel = float(np.linalg.norm(item.acceleration[:3]))
            extra = ""
            if item.contact.kind == "6d":
                extra = (f", turning at {np.linalg.norm(item.velocity[3:]):.3g} rad/s and "
                         f"{np.linalg.norm(item.acceleration[3:]):.3g} rad/s²")
            warnings.append(
                f"contact '{item.contact.frame}' is violated: the state moves its frame at "
                f"{speed:.3g} m/s and accelerates it at {accel:.3g} m/s²{extra} (world axes; "
                "a held contact stays still): the base and joint accelerations do not keep "
                "it on the ground, so the forces are those of a different motion")
    result_info["contact_motion"] = {
        "axes": "world", "violated": any(item.violated for item in motion),
        "contacts": records,
        "units": {"velocity": "m/s", "acceleration": "m/s²", "angular_velocity": "rad/s",
                  "angular_acceleration": "rad/s²"}}
    return warnings



def moving_contacts(robot: RobotModel, state: dict[str, np.ndarray], base: BaseState | None,
                    contacts: list[Contact]) -> list[str]:
    """forward's contacts are held where they are: a warning for each frame the
    state's velocities move (J q̇ ≠ 0), which no held contact does."""
    if base is None or not robot.floating:
        return []
    q = configuration(robot, state["q"], base)
    v = full_velocity(robot, base, state["qd"])
    moving = contact_motion(robot, q, v, np.zeros(robot.model.nv), contacts)
    return [f"contact '{m.contact.frame}' moves at {np.linalg.norm(m.velocity[:3]):.3g} "
            "m/s in this state (J q̇ ≠ 0, world axes): a held contact does not, so the "
            "constrained q̈ keeps it moving as it is"
            for m in moving if np.abs(m.velocity).max() > 1e-9 * max(1.0, float(
                np.abs(v).max()))]


class CarriedWrench(NamedTuple):
    """A wrench (and a payload's weight) on a floating robot, carried by its joints and
    its base or contacts.

    Attributes:
        tau: joint torques [N·m] or [N] of Jᵀ F and the payload's weight.
        wrench_torque: those of Jᵀ F alone.
        base_wrench: what the base still needs, world axes at its origin [N, N·m].
        balance: the contacts' forces, or None without contacts.
    """

    tau: np.ndarray
    wrench_torque: np.ndarray
    base_wrench: np.ndarray
    balance: Balance | None


def carried_wrench(robot: RobotModel, unloaded: RobotModel | None, positions: np.ndarray,
                   wrench: Wrench, base: BaseState, contacts: list[Contact],
                   friction_coefficient: float) -> CarriedWrench:
    """`wrench` of a floating robot: Jᵀ F over the free-flyer (and the payload's weight,
    g of `robot` less g of `unloaded`), its base rows balanced by the contacts' minimum-
    norm forces (`contacts.balance`) or left to the base.

    Args:
        robot: the floating model (with its payload); unloaded: the same without it, or
            None without a payload.
        positions: the user's joint positions [rad] or [m]; base: the base's pose.
        wrench: what the robot exerts; contacts, friction_coefficient: as `gravity`'s.
    """
    from robodyn.dynamics.wrench import wrench_forces  # loaded already: `wrench` is given

    model = robot.model
    q = configuration(robot, positions, base)
    exerted = wrench_forces(robot, q, wrench)
    total = exerted.copy()
    if unloaded is not None:
        total += (np.array(pin.computeGeneralizedGravity(model, robot.data, q))
                  - np.array(pin.computeGeneralizedGravity(unloaded.model, unloaded.data, q)))
    balanced = None
    if contacts:
        balanced = balance(robot, q, total, contacts, friction_coefficient)
        total = balanced.joint_forces
        exerted = balance(robot, q, exerted, contacts, friction_coefficient,
                          detail=False).joint_forces
    return CarriedWrench(robot.reduce(total), robot.reduce(exerted),
                         world_wrench(base, total[:6]), balanced)
