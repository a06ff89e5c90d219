"""Holding-torque envelopes: each joint's gravity torque over its range, for reports.

For joint j, its position sweeps a grid over its range while every other joint takes
each sampled pose in turn; the envelope is the smallest and largest τ_j over those
poses at each grid point. With a payload, τ = g₀ + m (g₁ − g₀) from the model with a
1 kg payload (holding torque is affine in the payload mass).
"""

from __future__ import annotations

from typing import TypedDict

import numpy as np
import pinocchio as pin

from robodyn.checks.sampling import joint_ranges
from robodyn.dynamics.batch import inverse_dynamics_batch
from robodyn.model import RobotModel

GRID = 41  # positions per joint range


class Envelope(TypedDict):
    """`holding_envelope`'s result (see there)."""

    names: list[str]
    positions: np.ndarray
    bare: tuple[np.ndarray, np.ndarray]
    loaded: tuple[np.ndarray, np.ndarray] | None
    effort: np.ndarray
    prismatic: list[bool]
    mass: float


def holding_envelope(robot: RobotModel, poses: np.ndarray, unit: RobotModel | None = None,
                     mass: float = 0.0, grid: int = GRID) -> Envelope:
    """The holding-torque envelope of every joint, without and with a payload.

    Args:
        robot: the model without payload.
        poses: sampled joint positions (S, n) [rad] or [m] for the other joints.
        unit: the same model carrying a 1 kg payload, or None.
        mass: the payload's mass [kg].
        grid: positions per joint range.

    Returns:
        "names", "positions" (n, grid) [rad] or [m], "bare" and "loaded" (None without
        a payload) as (lowest, highest) arrays (n, grid) [N·m] or [N], "effort" limits
        (NaN where none), "prismatic" per joint, "mass" [kg].
    """
    lower, upper = joint_ranges(robot)
    n, count = len(robot.names), len(poses)
    positions = np.linspace(lower, upper, grid).T
    zero = np.zeros((grid * count, n))
    pools = {id(m): pin.ModelPool(m.model, 2) for m in (robot, unit) if m is not None}
    bare = np.empty((2, n, grid))
    loaded = np.empty((2, n, grid)) if unit is not None else None
    for j in range(n):
        swept = np.repeat(poses[None, :, :], grid, axis=0)  # (grid, S, n)
        swept[:, :, j] = positions[j][:, None]
        states = swept.reshape(grid * count, n)

        def torque(model: RobotModel, j: int = j, states: np.ndarray = states) -> np.ndarray:
            tau = inverse_dynamics_batch(model, states, zero, zero, friction=False,
                                         threads=2, pool=pools[id(model)])
            return tau[:, j].reshape(grid, count)

        without = torque(robot)
        bare[:, j] = without.min(axis=1), without.max(axis=1)
        if unit is not None and loaded is not None:
            carried = without + mass * (torque(unit) - without)
            loaded[:, j] = carried.min(axis=1), carried.max(axis=1)
    effort = np.array([np.nan if j.effort is None or j.effort <= 0 else j.effort
                       for j in robot.joints])
    return {"names": list(robot.names), "positions": positions,
            "bare": (bare[0], bare[1]),
            "loaded": None if loaded is None else (loaded[0], loaded[1]),
            "effort": effort, "prismatic": list(robot.prismatic), "mass": mass}
