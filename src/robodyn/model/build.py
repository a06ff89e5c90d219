"""Building a `RobotModel` from a description: the only place Pinocchio reads a URDF.

Gravity, a payload, rotor inertia and a rotor side file's friction are applied here,
and the model is checked against the description it came from.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pinocchio as pin

from robodyn.description.records import Description, Joint
from robodyn.errors import InputError, ModelError, NameNotFound
from robodyn.model.robot_model import (
    BASES,
    MAX_JOINTS,
    MOVING_TYPES,
    STANDARD_GRAVITY,
    ModelJoint,
    Payload,
    RobotModel,
)
from robodyn.model.urdfdom import _urdfdom_words, captured_stderr


def build_model(
    description: Description,
    *,
    gravity: tuple[float, float, float] | np.ndarray = STANDARD_GRAVITY,
    payload: Payload | None = None,
    armature: Mapping[str, float] | None = None,
    mimic: bool = True,
    base: str = "fixed",
    friction: Mapping[str, Mapping[str, float]] | None = None,
) -> RobotModel:
    """Build the Pinocchio model of a description.

    Args:
        description: the loaded URDF.
        gravity: the gravity vector in the world frame [m/s²].
        payload: a load to attach, or None.
        armature: rotor inertia reflected to each named joint [kg·m²] or [kg].
        mimic: couple mimic joints to their drivers (False: every joint independent,
            each mimic joint a joint of the user's own).
        base: "fixed" (the root link welded to the world) or "floating" (a free-flyer at
            the root; a URDF whose root joint is already floating uses that joint).
        friction: per named joint, "damping" and/or "friction" replacing its URDF
            <dynamics> values, and "offset", a constant torque (a rotor side file's).

    Returns:
        The model.

    Raises:
        ModelError: Pinocchio rejects the text, a floating or planar joint, no moving
            joint, a mimic of a fixed joint or a cycle of mimics, or a model that
            disagrees with the description.
        InputError: an unknown payload frame or armature joint.
    """
    root_joint = _refuse_unsupported(description, base)
    with captured_stderr() as said:
        try:
            if base == "floating" and root_joint is None:
                model = pin.buildModelFromXML(description.text, pin.JointModelFreeFlyer())
            else:
                model = pin.buildModelFromXML(description.text)
        except (RuntimeError, ValueError) as exc:
            detail = _urdfdom_words(said.read()) or str(exc)
            raise ModelError(
                f"{description.path}: Pinocchio cannot build the model: {detail}") from exc
    model.gravity.linear = np.asarray(gravity, dtype=float)
    joints, mimics = _model_joints(model, description, mimic, base == "floating")
    if friction:
        joints, mimics = _replace_friction(joints, mimics, friction)
    _check_agreement(model, description)
    notes = [] if root_joint is None else _world_pose_root(model, description, root_joint)
    robot = RobotModel(description, model, None, joints, mimics, base=base,
                       base_frame=None if base == "fixed" else (
                           description.root if root_joint is None else root_joint.child),
                       notes=notes)
    if armature:
        _apply_armature(robot, armature)
    if payload is not None:
        _attach_payload(robot, payload)
    robot.data = model.createData()
    return robot


def _refuse_unsupported(description: Description, base: str) -> Joint | None:
    """Too many joints for Pinocchio's memory, or joints the base cannot have.

    Returns:
        The URDF's own floating root joint, when the base is floating and it has one.
    """
    if base not in BASES:
        raise InputError(f"--base: '{base}' is not a base", "use fixed or floating")
    moving = sum(joint.type != "fixed" for joint in description.joints)
    if moving > MAX_JOINTS:
        raise ModelError(
            f"{description.path}: robot '{description.name}' has {moving} moving joints; "
            f"robodyn models at most {MAX_JOINTS} (Pinocchio's data for 300 already needs "
            "about 2 GB)", "split the description, or fix the joints you do not need")
    root_joint = None
    for joint in description.joints:
        if joint.type == "floating" and base == "floating" and root_joint is None and (
                joint.parent == description.root):
            root_joint = joint
            continue
        if joint.type in ("floating", "planar"):
            where = ("a floating base is its root joint only" if joint.type == "floating"
                     else "robodyn does not model planar joints")
            raise ModelError(
                f"{description.where(joint.line)}: joint '{joint.name}' is {joint.type}; "
                f"{where}",
                "give --base floating for a floating root joint" if (
                    joint.type == "floating" and joint.parent == description.root)
                else "make the joint fixed, or split the robot at it")
    return root_joint



def _world_pose_root(model: pin.Model, description: Description, joint: Joint) -> list[str]:
    """Make the URDF's own floating root joint's pose the base's pose in the world.

    Pinocchio places that joint at its <origin> and composes the configuration's pose
    after it; robodyn's base pose (--base-pose, a run's base columns, the twist and
    wrench in world axes) is the base link's pose in the world, as for a free-flyer
    root. The joint's placement becomes the identity, and a note says what the <origin>
    said.

    Returns:
        The note, or none when the <origin> is the identity.
    """
    placement = pin.SE3(model.jointPlacements[1])  # a copy: the model's is replaced
    if placement.isIdentity(1e-12):
        return []
    model.jointPlacements[1] = pin.SE3.Identity()
    xyz = " ".join(f"{v + 0.0:g}" for v in placement.translation)  # + 0.0: no −0
    rpy = " ".join(f"{v + 0.0:g}" for v in pin.rpy.matrixToRpy(placement.rotation))
    return [f"{description.where(joint.line)}: the floating root joint '{joint.name}' "
            f"places '{joint.child}' at xyz {xyz} rpy {rpy} in its <origin>; the base pose "
            "(--base-pose, default the world origin) is that link's pose in the world and "
            "replaces it"]


def _drivers(description: Description, couple: bool) -> dict[str, tuple[str, float, float]]:
    """Mimic joint → (independent driver, multiplier, offset), chains of mimics resolved.

    Raises:
        ModelError: a mimic of a fixed joint, or mimics that follow each other in a cycle.
    """
    if not couple:
        return {}
    by_name = {joint.name: joint for joint in description.joints}
    resolved: dict[str, tuple[str, float, float]] = {}
    for joint in description.joints:
        if joint.mimic is None or joint.type == "fixed":
            continue
        multiplier, offset, current, seen = 1.0, 0.0, joint, [joint.name]
        while current.mimic is not None:
            target = by_name[current.mimic.joint]
            multiplier, offset = (multiplier * current.mimic.multiplier,
                                  offset + multiplier * current.mimic.offset)
            if target.type == "fixed":
                raise ModelError(f"{description.where(joint.line)}: joint '{joint.name}' "
                                 f"mimics the fixed joint '{target.name}'",
                                 "mimic a moving joint, or make this one fixed")
            if target.name in seen:
                raise ModelError(f"{description.where(joint.line)}: the mimic joints "
                                 f"{', '.join(seen)} follow each other in a cycle",
                                 "let one of them be driven by no other joint")
            seen.append(target.name)
            current = target
        resolved[joint.name] = (current.name, multiplier, offset)
    return resolved


def _model_joints(model: pin.Model, description: Description, couple: bool, floating: bool
                  ) -> tuple[tuple[ModelJoint, ...], tuple[ModelJoint, ...]]:
    """The user's joints (file order) and the mimic joints, checked against the model.

    A floating base (Pinocchio's joint 1) is none of them.
    """
    drivers = _drivers(description, couple)
    moving = [j.name for j in description.joints if j.type in MOVING_TYPES]
    index: dict[str, int] = {}
    for name in moving:
        if name not in drivers:
            index[name] = len(index)
    first = 2 if floating else 1
    pinocchio = {model.names[i]: model.joints[i] for i in range(first, model.njoints)}
    if sorted(moving) != sorted(pinocchio):
        raise ModelError(f"{description.path}: Pinocchio's moving joints {sorted(pinocchio)} "
                         f"differ from the URDF's {sorted(moving)}")
    if not index and not floating:
        raise ModelError(
            f"{description.path}: robot '{description.name}' has no moving joint",
            "every joint is fixed (or follows another): there is nothing to compute with "
            "the root welded to the world; a free body (an object) computes with --base "
            "floating")
    joints, mimics = [], []
    for urdf in description.joints:
        if urdf.type not in MOVING_TYPES:
            continue
        entry = _model_joint(urdf, pinocchio[urdf.name])
        if urdf.name in drivers:
            driver, multiplier, offset = drivers[urdf.name]
            mimics.append(entry._replace(driver=index[driver], multiplier=multiplier,
                                         offset=offset))
        else:
            joints.append(entry._replace(position=index[urdf.name]))
    return tuple(joints), tuple(mimics)


def _model_joint(urdf: Joint, pin_joint: pin.JointModel) -> ModelJoint:
    """A ModelJoint from the URDF joint and Pinocchio's (neither a user joint's place nor
    a mimic's driver yet)."""
    continuous = urdf.type == "continuous"
    return ModelJoint(name=urdf.name, type=urdf.type, idx_q=pin_joint.idx_q, nq=pin_joint.nq,
                idx_v=pin_joint.idx_v,
                lower=None if continuous else urdf.lower,
                upper=None if continuous else urdf.upper,
                effort=urdf.effort, velocity=urdf.velocity,
                damping=urdf.damping, friction=urdf.friction)


def _check_agreement(model: pin.Model, description: Description) -> None:
    """Pinocchio read the same masses robodyn did (else one of them misread the file)."""
    ours = sum(link.inertial.mass for link in description.links if link.inertial)
    theirs = sum(inertia.mass for inertia in model.inertias)
    if abs(ours - theirs) > 1e-9 * max(abs(ours), abs(theirs), 1.0):
        raise ModelError(f"{description.path}: Pinocchio reads a total mass of {theirs:g} kg "
                         f"where robodyn reads {ours:g} kg",
                         "report this file: the two parsers disagree on it")


def _replace_friction(joints: tuple[ModelJoint, ...], mimics: tuple[ModelJoint, ...],
                      friction: Mapping[str, Mapping[str, float]]
                      ) -> tuple[tuple[ModelJoint, ...], tuple[ModelJoint, ...]]:
    """The joints with the damping and friction a side file gives in place of <dynamics>."""
    names = [joint.name for joint in joints + mimics]
    for name in friction:
        if name not in names:
            raise NameNotFound("--rotors", "moving joint", name, names)

    def replaced(joint: ModelJoint) -> ModelJoint:
        given = friction.get(joint.name, {})
        return joint._replace(damping=given.get("damping", joint.damping),
                              friction=given.get("friction", joint.friction),
                              torque_offset=given.get("offset", joint.torque_offset))

    return tuple(map(replaced, joints)), tuple(map(replaced, mimics))


def _apply_armature(robot: RobotModel, armature: Mapping[str, float]) -> None:
    """Add reflected rotor inertia to each named joint (Pinocchio's model.armature)."""
    index = {joint.name: joint.idx_v for joint in robot.every_joint}
    values = np.array(robot.model.armature, dtype=float)
    for name, value in armature.items():
        if name not in index:
            raise NameNotFound("--rotors", "moving joint", name, index)
        values[index[name]] += value
    robot.model.armature = values


def _attach_payload(robot: RobotModel, payload: Payload) -> None:
    """Append the payload's inertia to the joint that carries its frame."""
    name = payload.frame
    if not name:
        # dispatch point: the end-effector search (and its module) only for a payload
        # without a frame
        from robodyn.description.end_effector import end_effector

        name = end_effector(robot.description)
    frame = robot.model.frames[robot.frame_id(name, "--payload-frame")]
    if frame.parentJoint == 0:
        raise InputError(f"--payload-frame: frame '{name}' is fixed to the world: a payload "
                         "there loads no joint", "give a frame on the moving arm")
    inertia = pin.Inertia(payload.mass, np.asarray(payload.com, dtype=float),
                          np.asarray(payload.inertia, dtype=float))
    robot.model.appendBodyToJoint(frame.parentJoint, inertia, frame.placement)
    robot.payload_frame = name
