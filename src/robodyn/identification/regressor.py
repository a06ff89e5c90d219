"""The identification regressor: τ = Y(q, q̇, q̈) · x, stacked over the samples of a run.

x holds, in this order:

- per body of Pinocchio's model (one per moving joint, fixed links merged in, Pinocchio's
  joint order): the 10 numbers of `pin.Inertia.toDynamicParameters()`: m, m·cx, m·cy,
  m·cz, then the inertia about the joint frame's origin Ixx, Ixy, Iyy, Ixz, Iyz, Izz
  (SI); their columns are `pin.computeJointTorqueRegressor`'s, never written by hand;
- per joint of the model (mimic joints included): viscous friction b [N·m·s/rad]
  (column q̇), Coulomb friction c [N·m] (column sign q̇), armature [kg·m²] (column q̈);
- per user joint, with offsets: a constant torque [N·m] (column 1).

Every column is projected on the user's joints by the mimic coupling, τ = Gᵀ τ_full, as
every robodyn calculation is. Rows are (sample, joint); `weights` scales each row so the
noise of each joint counts once and slow samples, where the sign of q̇ (and so Coulomb
friction) is ill-defined, count less.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from robodyn.model import RobotModel

BODY_PARAMETERS = ("m", "mx", "my", "mz", "Ixx", "Ixy", "Iyy", "Ixz", "Iyz", "Izz")
JOINT_PARAMETERS = ("viscous", "coulomb", "armature")
SLOW_WEIGHT = 0.1  # the weight of a row whose joint moves slower than its slow speed


@dataclass(frozen=True)
class Layout:
    """Where each parameter sits in x.

    Attributes:
        bodies: per body, the moving joint that carries it (Pinocchio's joint order).
        joints: the model's joints with friction and armature columns (idx_v order).
        offsets: whether each user joint has an offset column.
        names: one name per column ("m:upper_arm_link", "viscous:elbow", "offset:elbow").
        links: per body, the link the moving joint carries (its child).
    """

    bodies: tuple[str, ...]
    joints: tuple[str, ...]
    user_joints: tuple[str, ...]
    offsets: bool
    names: tuple[str, ...]
    links: tuple[str, ...]

    @property
    def size(self) -> int:
        """Columns of the regressor."""
        return len(self.names)

    def body_slice(self, k: int) -> slice:
        """The 10 columns of body k."""
        return slice(10 * k, 10 * k + 10)

    def joint_column(self, kind: str, j: int) -> int:
        """The column of parameter `kind` ("viscous", "coulomb", "armature") of model
        joint j (index into `joints`)."""
        return 10 * len(self.bodies) + 3 * j + JOINT_PARAMETERS.index(kind)

    def offset_column(self, j: int) -> int:
        """The column of user joint j's offset (with offsets only)."""
        return 10 * len(self.bodies) + 3 * len(self.joints) + j


def layout(robot: RobotModel, offsets: bool = True) -> Layout:
    """The parameter layout of a model (fixed base)."""
    model = robot.model
    child = {joint.name: joint.child for joint in robot.description.joints}
    bodies = tuple(str(model.names[i]) for i in range(1, model.njoints))
    by_v = sorted(robot.every_joint, key=lambda joint: joint.idx_v)
    joints = tuple(joint.name for joint in by_v)
    users = tuple(joint.name for joint in robot.joints)
    links = tuple(child[name] for name in bodies)
    names = [f"{p}:{link}" for link in links for p in BODY_PARAMETERS]
    names += [f"{p}:{name}" for name in joints for p in JOINT_PARAMETERS]
    if offsets:
        names += [f"offset:{name}" for name in users]
    return Layout(bodies, joints, users, offsets, tuple(names), links)


def prior_parameters(robot: RobotModel, where: Layout) -> np.ndarray:
    """x of the model as built: its bodies, friction and armature; offsets from a rotor
    side file (else 0)."""
    model = robot.model
    x = np.zeros(where.size)
    for k in range(len(where.bodies)):
        x[where.body_slice(k)] = np.asarray(model.inertias[k + 1].toDynamicParameters())
    by_name = {joint.name: joint for joint in robot.every_joint}
    armature = np.asarray(model.armature, dtype=float)
    for j, name in enumerate(where.joints):
        joint = by_name[name]
        x[where.joint_column("viscous", j)] = joint.damping
        x[where.joint_column("coulomb", j)] = joint.friction
        x[where.joint_column("armature", j)] = armature[joint.idx_v]
    if where.offsets:
        for j, joint in enumerate(robot.joints):
            x[where.offset_column(j)] = joint.torque_offset
    return x


def regressor(robot: RobotModel, where: Layout, q: np.ndarray, qd: np.ndarray,
              qdd: np.ndarray) -> np.ndarray:
    """Y of every sample: shape (N, n_joints, columns), τ_user = Y @ x.

    Args:
        q, qd, qdd: (N, n) user joint positions [rad] or [m], velocities, accelerations.
    """
    model, data = robot.model, robot.data
    n_samples = len(q)
    configurations = robot.configurations(q).T
    v_full = robot.expand(qd)
    a_full = robot.expand(qdd)
    nb = 10 * len(where.bodies)
    full = np.zeros((n_samples, model.nv, where.size))
    bodies = full[:, :, :nb]
    torque_regressor = pin.computeJointTorqueRegressor
    for i in range(n_samples):  # Pinocchio has no batched form of the regressor
        bodies[i] = torque_regressor(model, data, configurations[i], v_full[i], a_full[i])
    idx = {joint.name: joint.idx_v for joint in robot.every_joint}
    for j, name in enumerate(where.joints):
        v = idx[name]
        full[:, v, where.joint_column("viscous", j)] = v_full[:, v]
        full[:, v, where.joint_column("coulomb", j)] = np.sign(v_full[:, v])
        full[:, v, where.joint_column("armature", j)] = a_full[:, v]
    reduced = _to_user_joints(robot, full)
    if where.offsets:
        for j in range(len(where.user_joints)):
            reduced[:, j, where.offset_column(j)] = 1.0
    return reduced


def _to_user_joints(robot: RobotModel, full: np.ndarray) -> np.ndarray:
    """Rows of Pinocchio's joints (N, nv, P) → the user's (N, n, P), contiguous: Gᵀ per
    sample (one matrix product), a reordering, or the array itself (no copy)."""
    if robot.coupled:
        return np.matmul(robot.coupling.T, full)
    users = np.arange(full.shape[1])
    order = robot.gather(users).astype(int)
    if len(order) == full.shape[1] and np.array_equal(order, users):
        return full
    return np.ascontiguousarray(full[:, order, :])


def slow_speeds(qd: np.ndarray) -> np.ndarray:
    """Per joint, the speed below which a sample's Coulomb sign is ill-defined [rad/s]:
    5 % of the joint's RMS speed (and at least 1e-3)."""
    rms = np.sqrt(np.mean(np.asarray(qd) ** 2, axis=0))
    return np.maximum(0.05 * rms, 1e-3)


def row_weights(qd: np.ndarray, noise: np.ndarray, slow: np.ndarray) -> np.ndarray:
    """Weights (N, n) of the rows: 1/σ_j, times `SLOW_WEIGHT` where |q̇_j| < slow_j."""
    factor = np.where(np.abs(qd) < slow, SLOW_WEIGHT, 1.0)
    return factor / np.asarray(noise)[None, :]
