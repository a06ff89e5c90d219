"""Warnings about a state: joint positions outside the URDF limits."""

from __future__ import annotations

import numpy as np

from robodyn.model import RobotModel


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
