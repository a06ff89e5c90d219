"""Configurations sampled within the joint limits, seeded and reproducible."""

from __future__ import annotations

import numpy as np

from robodyn.model import RobotModel

UNLIMITED = 1e3  # [rad] or [m]: wider limits (the ±1e16 idiom) mean "no limit"


def joint_ranges(robot: RobotModel) -> tuple[np.ndarray, np.ndarray]:
    """Lower and upper position per joint: URDF limits, else ±π rad or ±0.1 m."""
    lower, upper = [], []
    for joint in robot.joints:
        default = 0.1 if joint.prismatic else np.pi
        low = -default if joint.lower is None or joint.lower < -UNLIMITED else joint.lower
        high = default if joint.upper is None or joint.upper > UNLIMITED else joint.upper
        lower.append(low)
        upper.append(max(high, low))
    return np.array(lower), np.array(upper)


def sample_positions(robot: RobotModel, count: int, seed: int) -> np.ndarray:
    """`count` joint-position vectors drawn uniformly within the ranges, shape (count, n)
    in the user's joint order; drawn joint by joint in Pinocchio's order (the tree's,
    each link's children by name), so a file with its elements reordered gets the same
    poses."""
    lower, upper = joint_ranges(robot)
    order = np.argsort([joint.idx_v for joint in robot.joints], kind="stable")
    drawn = np.random.default_rng(seed).uniform(lower[order], upper[order],
                                                (count, len(lower)))
    poses = np.empty_like(drawn)
    poses[:, order] = drawn
    return poses
