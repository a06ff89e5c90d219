"""Building the Pinocchio model of a description: the only module that does so.

The model is built from the description's exact text (`pin.buildModelFromXML`) with every
joint independent. Mimic joints are coupled here, by the linear map of the user's joint
values to Pinocchio's (q_full = G q + offset, v_full = G v), so every algorithm runs on
the uncoupled model and every result is projected through G: τ = Gᵀ τ_full,
M = Gᵀ M_full G. That is exact, works for every mimic Pinocchio's parser cannot couple,
and makes forward dynamics of coupled robots possible (Pinocchio's ABA refuses mimic
joints). Gravity, a payload and rotor inertia (armature) are applied here.

The user's joints are the moving, non-mimic joints in the order the URDF file lists them
(Pinocchio orders joints depth-first, which differs on branched robots). A floating base
is Pinocchio's free-flyer at the root (or the URDF's own floating root joint): its six
degrees of freedom come first in Pinocchio's vectors and are never one of the user's
joints; its pose is given apart (`configurations(…, base=…)`).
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

from robodyn.description import Description, Joint
from robodyn.errors import InputError, ModelError, NameNotFound

MOVING_TYPES = ("revolute", "continuous", "prismatic")
MAX_JOINTS = 150  # Pinocchio's data grows ~ n³: 300 joints take 1.8 GB, 1000 exhaust 24 GB
STANDARD_GRAVITY = (0.0, 0.0, -9.81)  # Pinocchio's and MuJoCo's default
BASES = ("fixed", "floating")
IDENTITY_POSE = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)  # x y z, quaternion x y z w


@dataclass(frozen=True)
class ModelJoint:
    """A joint of the Pinocchio model with a degree of freedom.

    Attributes:
        name, type: as in the URDF ("revolute", "continuous", "prismatic").
        idx_q, nq: where it sits in Pinocchio's configuration (a continuous joint has nq 2).
        idx_v: its index in Pinocchio's velocities, accelerations and torques.
        lower, upper: position limits in [rad] or [m] (None for continuous or absent).
        effort, velocity: limits in [N·m] or [N], [rad/s] or [m/s] (None when absent).
        damping, friction: viscous [N·m·s/rad] and Coulomb [N·m] friction from <dynamics>.
        index: its place in the user's vectors, or None for a mimic joint.
        driver, multiplier, offset: for a mimic joint, the user joint it follows:
            q = multiplier · q_driver + offset.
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
    index: int | None = None
    driver: int | None = None
    multiplier: float = 1.0
    offset: float = 0.0

    @property
    def prismatic(self) -> bool:
        """Whether the joint translates (values in m, forces in N)."""
        return self.type == "prismatic"


@dataclass(frozen=True)
class Payload:
    """A rigid load attached to a frame.

    Attributes:
        mass: in [kg].
        frame: the frame it is attached to, or None for the end effector.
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
    """A description with its (uncoupled) Pinocchio model, data and joint coupling.

    Attributes:
        description: what the URDF says.
        model, data: Pinocchio's model, every joint independent, and a data for it.
        joints: the user's joints, in the URDF file's order (the order of every vector).
        mimics: the mimic joints, each driven by one of `joints`.
        payload_frame: the frame carrying the payload, or None without one.
        notes: what the user should be told about the model.
        base: "fixed" (the root link welded to the world) or "floating" (a free-flyer).
        base_frame: the link the floating base moves (the root link), or None.
    """

    description: Description
    model: Any
    data: Any
    joints: tuple[ModelJoint, ...]
    mimics: tuple[ModelJoint, ...] = ()
    payload_frame: str | None = None
    notes: list[str] = field(default_factory=list)
    base: str = "fixed"
    base_frame: str | None = None

    def __post_init__(self) -> None:
        self._order = np.array([joint.idx_v for joint in self.joints], dtype=int)
        n, nv = len(self.joints), self.model.nv
        self.coupling = np.zeros((nv, n))
        self.coupling[self._order, np.arange(n)] = 1.0
        for mimic in self.mimics:
            self.coupling[mimic.idx_v, mimic.driver] += mimic.multiplier

    @property
    def names(self) -> list[str]:
        """The user's joints' names, in order."""
        return [joint.name for joint in self.joints]

    @property
    def prismatic(self) -> list[bool]:
        """Per user joint, whether it is prismatic."""
        return [joint.prismatic for joint in self.joints]

    @property
    def coupled(self) -> bool:
        """Whether mimic joints couple the model's joints (else G is a permutation)."""
        return bool(self.mimics)

    @property
    def floating(self) -> bool:
        """Whether the base is a free body (six degrees of freedom first in Pinocchio's v)."""
        return self.base == "floating"

    @property
    def every_joint(self) -> tuple[ModelJoint, ...]:
        """The user's joints, then the mimic joints."""
        return self.joints + self.mimics

    def frame_names(self) -> list[str]:
        """Every frame a user may name: links, then joints, in file order."""
        return [link.name for link in self.description.links] + [
            joint.name for joint in self.description.joints]

    def frame_id(self, name: str, what: str = "--frame") -> int:
        """The Pinocchio index of a frame, preferring the link (body) frame of that name.

        Raises:
            NameNotFound: no such frame; suggests the closest and lists them all.
        """
        import pinocchio as pin

        if name not in self.frame_names() or not self.model.existFrame(name):
            raise NameNotFound(what, "frame", name, self.frame_names())
        if self.model.existFrame(name, pin.FrameType.BODY):
            return int(self.model.getFrameId(name, pin.FrameType.BODY))
        return int(self.model.getFrameId(name))

    # ---------------------------------------------------------------- coordinates

    def configurations(self, positions: np.ndarray, base: np.ndarray | None = None
                       ) -> np.ndarray:
        """Pinocchio configurations of user joint positions (and base poses).

        Args:
            positions: shape (N, n_joints), [rad] or [m] per user joint.
            base: floating base only: poses (N, 7) or (7,), x y z [m] and a unit quaternion
                x y z w; default the identity at the origin.

        Returns:
            Shape (nq, N): what `pin.integrate(model, pin.neutral(model), G q + offset)`
            gives, computed joint by joint for a whole batch.
        """
        positions = np.atleast_2d(np.asarray(positions, dtype=float))
        q = np.empty((self.model.nq, positions.shape[0]))
        if self.floating:
            pose = np.asarray(IDENTITY_POSE if base is None else base, dtype=float)
            q[:7] = np.broadcast_to(pose, (positions.shape[0], 7)).T
        for joint in self.every_joint:
            if joint.index is not None:
                values = positions[:, joint.index]
            else:
                values = joint.multiplier * positions[:, joint.driver] + joint.offset
            if joint.nq == 1:
                q[joint.idx_q] = values
            else:  # continuous: unit complex number
                q[joint.idx_q] = np.cos(values)
                q[joint.idx_q + 1] = np.sin(values)
        return q

    def configuration(self, positions: np.ndarray, base: np.ndarray | None = None
                      ) -> np.ndarray:
        """The Pinocchio configuration (nq,) of one vector of user joint positions (and,
        for a floating base, its pose x y z qx qy qz qw)."""
        return self.configurations(np.asarray(positions, dtype=float)[None, :], base)[:, 0]

    def expand(self, values: np.ndarray) -> np.ndarray:
        """Velocities or accelerations (…, n) of the user's joints → Pinocchio's (…, nv)."""
        values = np.asarray(values, dtype=float)
        if self.coupled:
            return values @ self.coupling.T
        full = np.zeros((*values.shape[:-1], self.model.nv))
        full[..., self._order] = values
        return full

    def reduce(self, torques: np.ndarray) -> np.ndarray:
        """Pinocchio's generalized forces (…, nv) → the user's joints (…, n): Gᵀ τ."""
        torques = np.asarray(torques, dtype=float)
        if self.coupled:
            return torques @ self.coupling
        return torques[..., self._order]

    def gather(self, values: np.ndarray) -> np.ndarray:
        """The user's joints' entries of a motion vector (…, nv): positions' rates,
        velocities, accelerations (a mimic joint's follow from its driver's)."""
        return np.asarray(values)[..., self._order]

    def reduce_matrix(self, matrix: np.ndarray) -> np.ndarray:
        """A matrix of Pinocchio's velocity space (nv × nv) → the user's: Gᵀ A G."""
        if self.coupled:
            return self.coupling.T @ matrix @ self.coupling
        return matrix[np.ix_(self._order, self._order)]


def build_model(
    description: Description,
    *,
    gravity: tuple[float, float, float] | np.ndarray = STANDARD_GRAVITY,
    payload: Payload | None = None,
    armature: dict[str, float] | None = None,
    mimic: bool = True,
    base: str = "fixed",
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

    Returns:
        The model.

    Raises:
        ModelError: Pinocchio rejects the text, a floating or planar joint, no moving
            joint, a mimic of a fixed joint or a cycle of mimics, or a model that
            disagrees with the description.
        InputError: an unknown payload frame or armature joint.
    """
    import pinocchio as pin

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
    _check_agreement(model, description)
    robot = RobotModel(description, model, None, joints, mimics, base=base,
                       base_frame=None if base == "fixed" else (
                           description.root if root_joint is None else root_joint.child))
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
            captured.text = sink.read(65536).decode("utf-8", "replace")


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


def _model_joints(model: Any, description: Description, couple: bool, floating: bool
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
            "every joint is fixed (or follows another): there is nothing to compute")
    joints, mimics = [], []
    for urdf in description.joints:
        if urdf.type not in MOVING_TYPES:
            continue
        entry = _model_joint(urdf, pinocchio[urdf.name])
        if urdf.name in drivers:
            driver, multiplier, offset = drivers[urdf.name]
            mimics.append(ModelJoint(**{**entry, "driver": index[driver],
                                        "multiplier": multiplier, "offset": offset}))
        else:
            joints.append(ModelJoint(**entry, index=index[urdf.name]))
    return tuple(joints), tuple(mimics)


def _model_joint(urdf: Joint, pin_joint: Any) -> dict[str, Any]:
    """The fields of a ModelJoint from the URDF joint and Pinocchio's."""
    continuous = urdf.type == "continuous"
    return dict(name=urdf.name, type=urdf.type, idx_q=pin_joint.idx_q, nq=pin_joint.nq,
                idx_v=pin_joint.idx_v,
                lower=None if continuous else urdf.lower,
                upper=None if continuous else urdf.upper,
                effort=urdf.effort, velocity=urdf.velocity,
                damping=urdf.damping, friction=urdf.friction)


def _check_agreement(model: Any, description: Description) -> None:
    """Pinocchio read the same masses robodyn did (else one of them misread the file)."""
    ours = sum(link.inertial.mass for link in description.links if link.inertial)
    theirs = sum(inertia.mass for inertia in model.inertias)
    if abs(ours - theirs) > 1e-9 * max(abs(ours), abs(theirs), 1.0):
        raise ModelError(f"{description.path}: Pinocchio reads a total mass of {theirs:g} kg "
                         f"where robodyn reads {ours:g} kg",
                         "report this file: the two parsers disagree on it")


def _apply_armature(robot: RobotModel, armature: dict[str, float]) -> None:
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
    import pinocchio as pin

    from robodyn.end_effector import end_effector

    name = payload.frame or end_effector(robot.description)
    frame = robot.model.frames[robot.frame_id(name, "--payload-frame")]
    if frame.parentJoint == 0:
        raise InputError(f"--payload-frame: frame '{name}' is fixed to the world: a payload "
                         "there loads no joint", "give a frame on the moving arm")
    inertia = pin.Inertia(payload.mass, np.asarray(payload.com, dtype=float),
                          np.asarray(payload.inertia, dtype=float))
    robot.model.appendBodyToJoint(frame.parentJoint, inertia, frame.placement)
    robot.payload_frame = name
