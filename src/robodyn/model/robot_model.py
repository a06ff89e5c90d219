"""The model robodyn computes on: Pinocchio's model of a description and its joints.

`RobotModel` maps the user's joints (file order, mimic joints coupled) to Pinocchio's
vectors and back; `build.py` makes one.
"""

from collections.abc import Mapping
from types import MappingProxyType
from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from robodyn.description.records import Description
from robodyn.errors import InputError, NameNotFound

MOVING_TYPES = ("revolute", "continuous", "prismatic")
MAX_JOINTS = 150  # Pinocchio's data grows ~ n³: 300 joints take 1.8 GB, 1000 exhaust 24 GB
STANDARD_GRAVITY = (0.0, 0.0, -9.81)  # Pinocchio's and MuJoCo's default
BASES = ("fixed", "floating")
_NONE: Mapping[str, Any] = MappingProxyType({})  # an empty mapping no one can fill
IDENTITY_POSE = (0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0)  # x y z, quaternion x y z w


class ModelJoint(NamedTuple):
    """A joint of the Pinocchio model with a degree of freedom.

    Attributes:
        name, type: as in the URDF ("revolute", "continuous", "prismatic").
        idx_q, nq: where it sits in Pinocchio's configuration (a continuous joint has nq 2).
        idx_v: its index in Pinocchio's velocities, accelerations and torques.
        lower, upper: position limits in [rad] or [m] (None for continuous or absent).
        effort, velocity: limits in [N·m] or [N], [rad/s] or [m/s] (None when absent).
        damping, friction: viscous [N·m·s/rad] and Coulomb [N·m] friction from <dynamics>.
        position: its place in the user's vectors, or None for a mimic joint.
        driver, multiplier, offset: for a mimic joint, the user joint it follows:
            q = multiplier · q_driver + offset.
        torque_offset: a constant torque added to the joint's τ [N·m] or [N] (a rotor
            side file's `offset`; counted with friction).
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
    position: int | None = None
    driver: int | None = None
    multiplier: float = 1.0
    offset: float = 0.0
    torque_offset: float = 0.0

    @property
    def prismatic(self) -> bool:
        """Whether the joint translates (values in m, forces in N)."""
        return self.type == "prismatic"


class Payload(NamedTuple):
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


class Loads(NamedTuple):
    """What acts on the robot besides its own dynamics, as the user gave it (SI).

    Attributes:
        gravity: [m/s²], world frame.
        payload: a rigid load at a frame, or None.
        rotors: the rotor side file it came from, or None; armature: reflected rotor
            inertia per joint [kg·m²] or [kg]; joint_friction: per joint, the side
            file's "damping" [N·m·s/rad] and "friction" [N·m] replacing <dynamics>.
        friction: whether the URDF's damping and Coulomb friction apply.
    """

    gravity: tuple[float, float, float] = STANDARD_GRAVITY
    payload: Payload | None = None
    rotors: str | None = None
    armature: Mapping[str, float] = _NONE
    friction: bool = True
    joint_friction: Mapping[str, Mapping[str, float]] = _NONE


def symmetric(upper: np.ndarray) -> np.ndarray:
    """The symmetric matrix of Pinocchio's crba, which fills only the upper triangle."""
    upper = np.asarray(upper)
    return np.triu(upper) + np.triu(upper, 1).T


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

    # Compared by identity, as every model is its own. (A plain class: a dataclass costs
    # start-up time on every run.)

    def __init__(self, description: Description, model: pin.Model, data: pin.Data,
                 joints: tuple[ModelJoint, ...], mimics: tuple[ModelJoint, ...] = (),
                 payload_frame: str | None = None, notes: list[str] | None = None,
                 base: str = "fixed", base_frame: str | None = None) -> None:
        self.description = description
        self.model = model
        self.data = data
        self.joints = joints
        self.mimics = mimics
        self.payload_frame = payload_frame
        self.notes: list[str] = [] if notes is None else notes
        self.base = base
        self.base_frame = base_frame
        self._order = np.array([joint.idx_v for joint in self.joints], dtype=int)
        n, nv = len(self.joints), self.model.nv
        self.coupling = np.zeros((nv, n))
        self.coupling[self._order, np.arange(n)] = 1.0
        for mimic in self.mimics:
            self.coupling[mimic.idx_v, mimic.driver] += mimic.multiplier
        self._friction: tuple[np.ndarray, np.ndarray] | None = None
        self._offsets: np.ndarray | None = None
        self._maps = _CoordinateMaps(self.joints, self.model.nq, self.model.nv,
                                     self.floating)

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
    def identity_coordinates(self) -> bool:
        """Whether Pinocchio's q, v and τ are the user's vectors as they are (a fixed base,
        one coordinate per joint in file order, no mimic joint)."""
        return self._maps.identity

    @property
    def every_joint(self) -> tuple[ModelJoint, ...]:
        """The user's joints, then the mimic joints."""
        return self.joints + self.mimics

    def unknown_joint(self, missing: NameNotFound, what: str) -> InputError:
        """The error for a name given where a joint's value goes that is none of the
        user's joints: a mimic joint's (it follows its driver and takes no value: the
        message says whom and how), else `missing` as it is."""
        for mimic in self.mimics:
            if mimic.name == missing.name:
                driver = self.names[mimic.driver or 0]
                return InputError(
                    f"{what}: joint '{mimic.name}' is a mimic joint: it follows '{driver}' "
                    f"(q = {mimic.multiplier:g}·q_{driver} + {mimic.offset:g}) and takes no "
                    "value of its own", f"give {driver} instead")
        return missing

    def joint_friction(self) -> tuple[np.ndarray, np.ndarray]:
        """The URDF's viscous damping and Coulomb friction per Pinocchio velocity (nv,)
        [N·m·s/rad] and [N·m] (0 for a floating base), made once (read-only)."""
        if self._friction is None:
            damping, coulomb = np.zeros(self.model.nv), np.zeros(self.model.nv)
            for joint in self.every_joint:
                damping[joint.idx_v], coulomb[joint.idx_v] = joint.damping, joint.friction
            damping.flags.writeable = coulomb.flags.writeable = False
            self._friction = damping, coulomb
        return self._friction

    def torque_offsets(self) -> np.ndarray:
        """The rotor file's constant torque offsets per Pinocchio velocity (nv,) [N·m] or
        [N] (0 without one), made once (read-only)."""
        if self._offsets is None:
            offsets = np.zeros(self.model.nv)
            for joint in self.every_joint:
                offsets[joint.idx_v] = joint.torque_offset
            offsets.flags.writeable = False
            self._offsets = offsets
        return self._offsets

    def frame_names(self) -> list[str]:
        """Every frame a user may name: links, then joints, in file order."""
        return [link.name for link in self.description.links] + [
            joint.name for joint in self.description.joints]

    def frame_id(self, name: str, what: str = "--frame") -> int:
        """The Pinocchio index of a frame, preferring the link (body) frame of that name.

        Raises:
            NameNotFound: no such frame; suggests the closest and lists them all.
        """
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
            gives, computed for a whole batch (the joints' index maps made once).
        """
        positions = np.atleast_2d(np.asarray(positions, dtype=float))
        q = np.empty((self.model.nq, positions.shape[0]))
        if self.floating:
            pose = np.asarray(IDENTITY_POSE if base is None else base, dtype=float)
            q[:7] = np.broadcast_to(pose, (positions.shape[0], 7)).T
        self._maps.fill(q, positions.T, self.mimics)
        return q

    def configuration(self, positions: np.ndarray, base: np.ndarray | None = None
                      ) -> np.ndarray:
        """The Pinocchio configuration (nq,) of one vector of user joint positions (and,
        for a floating base, its pose x y z qx qy qz qw)."""
        positions = np.asarray(positions, dtype=float)
        maps = self._maps
        if maps.identity:
            return positions.copy()
        q = np.empty(self.model.nq)
        if self.floating:
            q[:7] = IDENTITY_POSE if base is None else base
        maps.fill(q, positions, self.mimics)
        return q

    def expand(self, values: np.ndarray) -> np.ndarray:
        """Velocities or accelerations (…, n) of the user's joints → Pinocchio's (…, nv)."""
        values = np.asarray(values, dtype=float)
        if self.coupled:
            return values @ self.coupling.T
        if self._maps.in_order:
            return values.copy()
        full = np.zeros((*values.shape[:-1], self.model.nv))
        full[..., self._order] = values
        return full

    def reduce(self, torques: np.ndarray) -> np.ndarray:
        """Pinocchio's generalized forces (…, nv) → the user's joints (…, n): Gᵀ τ."""
        torques = np.asarray(torques, dtype=float)
        if self.coupled:
            return torques @ self.coupling
        if self._maps.in_order:
            return torques.copy()
        return torques[..., self._order]

    def gather(self, values: np.ndarray) -> np.ndarray:
        """The user's joints' entries of a motion vector (…, nv): positions' rates,
        velocities, accelerations (a mimic joint's follow from its driver's)."""
        if self._maps.in_order:
            return np.array(values)
        return np.asarray(values)[..., self._order]

    def reduce_matrix(self, matrix: np.ndarray) -> np.ndarray:
        """A matrix of Pinocchio's velocity space (nv × nv) → the user's: Gᵀ A G."""
        if self.coupled:
            return self.coupling.T @ matrix @ self.coupling
        if self._maps.in_order:
            return np.array(matrix)
        return matrix[np.ix_(self._order, self._order)]



class _CoordinateMaps:
    """Where the user's joints sit in Pinocchio's vectors, as index arrays made once (so a
    configuration is a few numpy calls, not a loop over joints).

    Attributes:
        linear_q, linear_from: the one-coordinate joints' places in q and in the user's
            vector; circle_q, circle_from: the continuous joints' (cos at circle_q, sin
            after it).
        in_order: the user's joints are Pinocchio's velocities one to one, in order (no
            base, no mimic joint), so velocities and torques need no reordering;
        identity: also q (no continuous joint), so a configuration is the vector itself.
    """

    def __init__(self, joints: tuple[ModelJoint, ...], nq: int, nv: int,
                 floating: bool) -> None:
        linear = [j for j in joints if j.nq == 1]
        circle = [j for j in joints if j.nq != 1]
        self.linear_q = np.array([j.idx_q for j in linear], dtype=int)
        self.linear_from = np.array([j.position for j in linear], dtype=int)
        self.circle_q = np.array([j.idx_q for j in circle], dtype=int)
        self.circle_from = np.array([j.position for j in circle], dtype=int)
        count = len(joints)
        self.in_order = (not floating and nv == count
                         and [j.idx_v for j in joints] == list(range(count)))
        self.identity = (self.in_order and nq == count and not circle
                         and [j.idx_q for j in joints] == list(range(count)))

    def fill(self, q: np.ndarray, positions: np.ndarray,
             mimics: tuple[ModelJoint, ...]) -> None:
        """Write the joints' coordinates into q (nq, …) from positions (n, …)."""
        q[self.linear_q] = positions[self.linear_from]
        if self.circle_q.size:
            angles = positions[self.circle_from]
            q[self.circle_q] = np.cos(angles)
            q[self.circle_q + 1] = np.sin(angles)
        for joint in mimics:
            values = joint.multiplier * positions[joint.driver] + joint.offset
            if joint.nq == 1:
                q[joint.idx_q] = values
            else:  # continuous: unit complex number
                q[joint.idx_q] = np.cos(values)
                q[joint.idx_q + 1] = np.sin(values)
