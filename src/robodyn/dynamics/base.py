"""A floating base: its pose, twist and acceleration, and the wrench on it, in world axes.

Pinocchio's free-flyer stores the pose as x y z and a quaternion (x y z w), and the twist
v = [Rᵀ ṗ, ω_local] in the base's own axes; robodyn's inputs and outputs are in world
axes, at the base origin. Conversions (measured against finite differences):

    v_lin = Rᵀ ṗ                 v_ang = Rᵀ ω
    a_lin = Rᵀ p̈ − v_ang × v_lin  a_ang = Rᵀ ω̇
"""

from __future__ import annotations

import functools
from dataclasses import dataclass

import numpy as np

from robodyn.errors import InputError
from robodyn.model import IDENTITY_POSE, RobotModel
from robodyn.model.rotations import quaternions_from_rpy


@dataclass(frozen=True)
class BaseState:
    """The state of a floating base, world axes, at its origin.

    Attributes:
        pose: x y z [m] and a unit quaternion qx qy qz qw.
        twist: linear velocity [m/s] and angular velocity [rad/s].
        acceleration: linear [m/s²] and angular [rad/s²].
    """

    pose: np.ndarray
    twist: np.ndarray
    acceleration: np.ndarray

    @staticmethod
    def at_rest(pose: np.ndarray | None = None) -> BaseState:
        """A base at rest, at `pose` (default the origin, unrotated)."""
        return BaseState(np.asarray(IDENTITY_POSE if pose is None else pose, dtype=float),
                         np.zeros(6), np.zeros(6))

    @functools.cached_property
    def rotation(self) -> np.ndarray:
        """The base's orientation in the world, a 3×3 rotation (made once per state)."""
        return rotation(self.pose)


def rotation(pose: np.ndarray) -> np.ndarray:
    """The rotation of a pose's quaternion (x y z w): `rotations`' arithmetic on one
    quaternion (without its batch's stacking)."""
    quaternion = np.asarray(pose[3:7], dtype=float)
    x, y, z, w = (quaternion / np.sqrt(np.add.reduce(quaternion * quaternion))).tolist()
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                     [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                     [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])


def rotations(quaternions: np.ndarray) -> np.ndarray:
    """The rotations (N, 3, 3) of quaternions (N, 4), x y z w, normalised first."""
    quaternions = np.asarray(quaternions, dtype=float)
    x, y, z, w = (quaternions / np.linalg.norm(quaternions, axis=1)[:, None]).T
    return np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)], -1),
        np.stack([2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)], -1),
        np.stack([2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)], -1),
    ], 1)


def pose_from(values: np.ndarray, what: str = "--base-pose") -> np.ndarray:
    """A pose from 6 values (x y z roll pitch yaw, R = Rz(yaw) Ry(pitch) Rx(roll)) or 7
    (x y z qx qy qz qw).

    Raises:
        InputError: another count, or a quaternion that is far from unit length.
    """
    values = np.asarray(values, dtype=float)
    if values.size == 6:
        return np.concatenate([values[:3], quaternions_from_rpy(values[None, 3:])[0]])
    if values.size == 7:
        norm = float(np.linalg.norm(values[3:]))
        if not 0.9 < norm < 1.1:
            raise InputError(f"{what}: the quaternion ({', '.join(f'{v:g}' for v in values[3:])})"
                             f" has length {norm:g}, not 1", "give qx qy qz qw of a rotation")
        return np.concatenate([values[:3], values[3:] / norm])
    raise InputError(f"{what}: expected 6 values (x y z roll pitch yaw) or 7 (x y z qx qy qz qw)"
                     f", got {values.size}")


def world_rates(quaternion: np.ndarray, rate: np.ndarray, second: np.ndarray
                ) -> tuple[np.ndarray, np.ndarray]:
    """World-axes ω and ω̇ (N, 3) of unit quaternions (N, 4), x y z w, and their first and
    second time derivatives: ω = 2 vec(q̇ ⊗ q̄) and ω̇ = 2 vec(q̈ ⊗ q̄) (the term
    q̇ ⊗ conj(q̇) = |q̇|² is real)."""

    def vector(p: np.ndarray) -> np.ndarray:  # vec(p ⊗ q̄)
        return (quaternion[:, 3:] * p[:, :3] - p[:, 3:] * quaternion[:, :3]
                - np.cross(p[:, :3], quaternion[:, :3]))

    return 2 * vector(rate), 2 * vector(second)


def cross(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a × b of two 3-vectors: `numpy.cross`'s products and differences, without its
    axis handling (a tenth of its time on one pair)."""
    a1, a2, a3 = a.tolist()
    b1, b2, b3 = b.tolist()
    return np.array([a2 * b3 - a3 * b2, a3 * b1 - a1 * b3, a1 * b2 - a2 * b1])


def local_velocity(state: BaseState) -> np.ndarray:
    """Pinocchio's free-flyer velocity [Rᵀ ṗ, Rᵀ ω] of a world-axes twist."""
    R = state.rotation
    return np.concatenate([R.T @ state.twist[:3], R.T @ state.twist[3:]])


def local_acceleration(state: BaseState) -> np.ndarray:
    """Pinocchio's free-flyer acceleration of world-axes p̈ and ω̇ (see the module)."""
    R = state.rotation
    velocity = local_velocity(state)
    return np.concatenate([R.T @ state.acceleration[:3] - cross(velocity[3:], velocity[:3]),
                           R.T @ state.acceleration[3:]])


def world_acceleration(state: BaseState, local: np.ndarray) -> np.ndarray:
    """World-axes p̈ and ω̇ of a free-flyer acceleration (the inverse of the above)."""
    R = state.rotation
    velocity = local_velocity(state)
    return np.concatenate([R @ (local[:3] + cross(velocity[3:], velocity[:3])),
                           R @ local[3:]])


def world_wrench(state: BaseState, local: np.ndarray) -> np.ndarray:
    """A generalized force on the free-flyer (base axes, about its origin) in world axes."""
    R = state.rotation
    return np.concatenate([R @ local[:3], R @ local[3:6]])


def full_velocity(robot: RobotModel, state: BaseState | None, joints: np.ndarray) -> np.ndarray:
    """Pinocchio's v of the user's joint velocities and the base's twist."""
    v = robot.expand(joints)
    if robot.floating and state is not None:
        v[:6] = local_velocity(state)
    return v


def full_acceleration(robot: RobotModel, state: BaseState | None,
                      joints: np.ndarray) -> np.ndarray:
    """Pinocchio's a of the user's joint accelerations and the base's acceleration."""
    a = robot.expand(joints)
    if robot.floating and state is not None:
        a[:6] = local_acceleration(state)
    return a


def configuration(robot: RobotModel, positions: np.ndarray,
                  state: BaseState | None) -> np.ndarray:
    """Pinocchio's q of the user's joint positions and the base's pose."""
    return robot.configuration(positions, None if state is None else state.pose)
