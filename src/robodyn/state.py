"""From the user's joint values to Pinocchio's configuration vector, and limit warnings.

The user gives one value per moving joint (an angle for a continuous joint); Pinocchio
stores a continuous joint as (cos θ, sin θ). Velocities, accelerations and torques are
the same vectors for both.
"""

from __future__ import annotations

import numpy as np

from robodyn.model import RobotModel


def configurations(robot: RobotModel, positions: np.ndarray) -> np.ndarray:
    """Pinocchio configurations of user joint positions.

    Args:
        robot: the model.
        positions: shape (N, n_joints), [rad] or [m] per joint.

    Returns:
        Shape (nq, N): what `pin.integrate(model, pin.neutral(model), positions)` gives,
        computed joint by joint for a whole batch.
    """
    positions = np.atleast_2d(positions)
    q = np.empty((robot.model.nq, positions.shape[0]))
    for column, joint in enumerate(robot.joints):
        values = positions[:, column]
        if joint.nq == 1:
            q[joint.idx_q] = values
        else:  # continuous: unit complex number
            q[joint.idx_q] = np.cos(values)
            q[joint.idx_q + 1] = np.sin(values)
    return q


def configuration(robot: RobotModel, positions: np.ndarray) -> np.ndarray:
    """The Pinocchio configuration (nq,) of one vector of user joint positions."""
    return configurations(robot, np.asarray(positions, dtype=float)[None, :])[:, 0]


def outside_limits(robot: RobotModel, positions: np.ndarray) -> list[str]:
    """Warnings for joints whose positions leave the URDF limits.

    Args:
        robot: the model.
        positions: shape (n_joints,) or (N, n_joints), [rad] or [m].

    Returns:
        One message per offending joint (with the number of samples for a batch).
    """
    positions = np.atleast_2d(positions)
    messages = []
    for column, joint in enumerate(robot.joints):
        if joint.lower is None or joint.upper is None:
            continue
        values = positions[:, column]
        outside = (values < joint.lower) | (values > joint.upper)
        count = int(outside.sum())
        if not count:
            continue
        unit = "m" if joint.prismatic else "rad"
        limits = f"[{joint.lower:g}, {joint.upper:g}] {unit}"
        if positions.shape[0] == 1:
            messages.append(f"joint '{joint.name}' at {values[0]:g} {unit} is outside its "
                            f"limits {limits}; computed anyway")
        else:
            messages.append(f"joint '{joint.name}' leaves its limits {limits} in {count} of "
                            f"{positions.shape[0]} samples; computed anyway")
    return messages
