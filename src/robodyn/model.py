"""Building the Pinocchio model of a description: the only module that does so.

The model is built from the description's exact text (`pin.buildModelFromXML`), with
mimic joints as Pinocchio mimic joints, and then checked against the description so the
two can never disagree. Gravity, a payload and rotor inertia (armature) are applied here.
"""

from __future__ import annotations

import contextlib
import os
import sys
import tempfile
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from robodyn.description import Description
from robodyn.errors import InputError, ModelError

MAX_JOINTS = 150  # Pinocchio's data grows ~ n³: 300 joints take 1.8 GB, 1000 exhaust 24 GB
STANDARD_GRAVITY = (0.0, 0.0, -9.81)  # Pinocchio's and MuJoCo's default


@dataclass(frozen=True)
class ModelJoint:
    """A joint with a degree of freedom of its own, as the user counts joints.

    Attributes:
        name, type: as in the URDF ("revolute", "continuous", "prismatic").
        idx_q, nq: where it sits in Pinocchio's configuration (a continuous joint has nq 2).
        idx_v: its index in velocities, accelerations and torques.
        lower, upper: position limits in [rad] or [m] (None for continuous or absent).
        effort, velocity: limits in [N·m] or [N], [rad/s] or [m/s] (None when absent).
        damping, friction: viscous [N·m·s/rad] and Coulomb [N·m] friction from <dynamics>.
    """

    name: str
    type: str
    idx_q: int
    nq: int
    idx_v: int
    lower: float | None
    upper: float | None
    effort: float | None
    velocity: float | None
    damping: float
    friction: float

    @property
    def prismatic(self) -> bool:
        """Whether the joint translates (values in m, forces in N)."""
        return self.type == "prismatic"


@dataclass(frozen=True)
class Payload:
    """A rigid load attached to a frame.

    Attributes:
        mass: in [kg].
        frame: the frame it is attached to, or None for the default (the deepest link).
        com: its centre of mass in that frame [m].
        inertia: its 3×3 inertia about its centre of mass, frame axes [kg·m²]
            (zeros: a point mass).
    """

    mass: float
    frame: str | None = None
    com: tuple[float, float, float] = (0.0, 0.0, 0.0)
    inertia: tuple[tuple[float, ...], ...] = ((0.0,) * 3,) * 3


@dataclass
class RobotModel:
    """A description with its Pinocchio model and data.

    Attributes:
        description: what the URDF says.
        model, data: Pinocchio's model and a data for it.
        joints: the moving joints, in Pinocchio's order (the order of every vector).
        payload_frame: the frame carrying the payload, or None without one.
    """

    description: Description
    model: Any
    data: Any
    joints: tuple[ModelJoint, ...]
    payload_frame: str | None = None
    notes: list[str] = field(default_factory=list)

    @property
    def names(self) -> list[str]:
        """The moving joints' names, in order."""
        return [joint.name for joint in self.joints]

    @property
    def prismatic(self) -> list[bool]:
        """Per moving joint, whether it is prismatic."""
        return [joint.prismatic for joint in self.joints]

    def frame_id(self, name: str) -> int:
        """The Pinocchio index of a frame, preferring the link (body) frame of that name.

        Raises:
            InputError: no such frame; lists the frames that exist (links, then joints).
        """
        import pinocchio as pin

        if not self.model.existFrame(name):
            frames = [link.name for link in self.description.links] + [
                joint.name for joint in self.description.joints]
            raise InputError(f"no frame named '{name}'", f"the frames are {', '.join(frames)}")
        if self.model.existFrame(name, pin.FrameType.BODY):
            return int(self.model.getFrameId(name, pin.FrameType.BODY))
        return int(self.model.getFrameId(name))


def build_model(
    description: Description,
    *,
    gravity: tuple[float, float, float] | np.ndarray = STANDARD_GRAVITY,
    payload: Payload | None = None,
    armature: dict[str, float] | None = None,
    mimic: bool = True,
) -> RobotModel:
    """Build the Pinocchio model of a description.

    Args:
        description: the loaded URDF.
        gravity: the gravity vector in the world frame [m/s²].
        payload: a load to attach, or None.
        armature: rotor inertia reflected to each named joint [kg·m²] or [kg].
        mimic: couple mimic joints to their drivers (False: every joint independent).

    Returns:
        The model, fixed base, with its moving joints in Pinocchio's order.

    Raises:
        ModelError: Pinocchio rejects the text, a floating or planar joint, no moving
            joint, or a model that disagrees with the description.
        InputError: an unknown payload frame or armature joint.
    """
    import pinocchio as pin

    moving = sum(joint.type != "fixed" for joint in description.joints)
    if moving > MAX_JOINTS:
        raise ModelError(
            f"{description.path}: robot '{description.name}' has {moving} moving joints; "
            f"robodyn models at most {MAX_JOINTS} (Pinocchio's data for 300 already needs "
            "about 2 GB)", "split the description, or fix the joints you do not need")
    unsupported = [j for j in description.joints if j.type in ("floating", "planar")]
    if unsupported:
        joint = unsupported[0]
        raise ModelError(
            f"{description.path}:{joint.line}: joint '{joint.name}' is {joint.type}; "
            "robodyn computes fixed-base robots",
            "make the joint fixed, or split the robot at it",
        )
    notes = []
    try:
        with captured_stderr() as said:
            model = pin.buildModelFromXML(description.text, mimic)
        independent_mimic = not mimic
    except (RuntimeError, ValueError) as exc:
        if not mimic or "mimic" not in str(exc):
            detail = _urdfdom_words(said.read()) or str(exc)
            raise ModelError(
                f"{description.path}: Pinocchio cannot build the model: {detail}") from exc
        with captured_stderr():
            model = pin.buildModelFromXML(description.text, False)  # its mimic limits
        independent_mimic = True
        mimics = [j.name for j in description.joints if j.mimic is not None]
        notes.append(f"Pinocchio cannot couple the mimic joints ({exc}); "
                     f"{', '.join(mimics)} are computed as independent joints")
    model.gravity.linear = np.asarray(gravity, dtype=float)
    joints = _moving_joints(model, description, independent_mimic)
    robot = RobotModel(description, model, None, joints, notes=notes)
    if armature:
        _apply_armature(robot, armature)
    if payload is not None:
        _attach_payload(robot, payload)
    robot.data = model.createData()
    return robot


def _urdfdom_words(text: str) -> str:
    """urdfdom's error lines without their source locations, joined with '; '."""
    import re

    text = re.sub(r"\s+at line \d+ in \S+", "", text)
    parts = [re.sub(r"^Error:\s*", "", part.strip()) for part in text.splitlines()]
    return "; ".join(part for part in parts if part)


class _Captured:
    """What a C library wrote to stderr while captured."""

    def __init__(self) -> None:
        self.text = ""

    def read(self) -> str:
        return self.text


@contextlib.contextmanager
def captured_stderr() -> Iterator[_Captured]:
    """Capture what C code (urdfdom inside Pinocchio) writes to file descriptor 2.

    Errors reach the user as one robodyn line, with urdfdom's words in it.
    """
    captured = _Captured()
    sys.stderr.flush()
    saved = os.dup(2)
    with tempfile.TemporaryFile() as sink:
        os.dup2(sink.fileno(), 2)
        try:
            yield captured
        finally:
            os.dup2(saved, 2)
            os.close(saved)
            sink.seek(0)
            captured.text = sink.read().decode("utf-8", "replace")


def _moving_joints(
    model: Any, description: Description, independent_mimic: bool
) -> tuple[ModelJoint, ...]:
    """The moving joints of the model, checked against the description.

    With `independent_mimic`, mimic joints count as joints of their own.
    """
    def moves(joint: Any) -> bool:
        return joint.type != "fixed" and (joint.mimic is None or independent_mimic)

    by_name = {joint.name: joint for joint in description.joints}
    joints = []
    for index in range(1, model.njoints):
        pin_joint = model.joints[index]
        if pin_joint.nv == 0:  # a mimic joint: driven by another
            continue
        name = model.names[index]
        urdf = by_name.get(name)
        if urdf is None or not moves(urdf):
            raise ModelError(f"{description.path}: Pinocchio's joint '{name}' is not a moving "
                             "joint of the URDF as robodyn read it")
        continuous = urdf.type == "continuous"
        joints.append(ModelJoint(
            name=name, type=urdf.type, idx_q=pin_joint.idx_q, nq=pin_joint.nq,
            idx_v=pin_joint.idx_v,
            lower=None if continuous else urdf.lower, upper=None if continuous else urdf.upper,
            effort=urdf.effort, velocity=urdf.velocity,
            damping=urdf.damping, friction=urdf.friction,
        ))
    expected = [joint.name for joint in description.joints if moves(joint)]
    if sorted(expected) != sorted(joint.name for joint in joints):
        raise ModelError(f"{description.path}: Pinocchio's moving joints "
                         f"{[j.name for j in joints]} differ from the URDF's {expected}")
    if not joints:
        raise ModelError(
            f"{description.path}: robot '{description.name}' has no moving joint",
            "every joint is fixed: there is nothing to compute",
        )
    return tuple(joints)


def _apply_armature(robot: RobotModel, armature: dict[str, float]) -> None:
    """Add reflected rotor inertia to each named joint (Pinocchio's model.armature)."""
    index = {joint.name: joint.idx_v for joint in robot.joints}
    values = np.array(robot.model.armature, dtype=float)
    for name, value in armature.items():
        if name not in index:
            raise InputError(f"rotor inertia for '{name}', which is not a moving joint",
                             f"the joints are {', '.join(index)}")
        values[index[name]] += value
    robot.model.armature = values


def default_payload_frame(robot: RobotModel) -> str:
    """The frame a payload goes on by default: the leaf link below the most moving joints."""
    description = robot.description
    parent_joint = {joint.child: joint for joint in description.joints}
    def depth(link: str) -> int:
        count = 0
        while link in parent_joint:
            joint = parent_joint[link]
            count += joint.moves
            link = joint.parent
        return count

    parents = {joint.parent for joint in description.joints}
    leaves = [link.name for link in description.links if link.name not in parents]
    return max(leaves, key=depth)


def _attach_payload(robot: RobotModel, payload: Payload) -> None:
    """Append the payload's inertia to the joint that carries its frame."""
    import pinocchio as pin

    name = payload.frame or default_payload_frame(robot)
    frame = robot.model.frames[robot.frame_id(name)]
    if frame.parentJoint == 0:
        raise InputError(f"payload frame '{name}' is fixed to the world: "
                         "a payload there loads no joint", "give a frame on the moving arm")
    inertia = pin.Inertia(payload.mass, np.asarray(payload.com, dtype=float),
                          np.asarray(payload.inertia, dtype=float))
    robot.model.appendBodyToJoint(frame.parentJoint, inertia, frame.placement)
    robot.payload_frame = name
