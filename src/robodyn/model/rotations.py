"""Orientations as the trajectory tables and a floating base's pose give them."""

from __future__ import annotations

import numpy as np


def quaternions_from_rpy(rpy: np.ndarray) -> np.ndarray:
    """Unit quaternions (N, 4), x y z w, of roll-pitch-yaw angles (N, 3) [rad],
    R = Rz(yaw) Ry(pitch) Rx(roll) (as `dynamics.base.pose_from`)."""
    half = np.asarray(rpy, dtype=float) / 2
    cr, cp, cy = np.cos(half).T
    sr, sp, sy = np.sin(half).T
    return np.column_stack([sr * cp * cy - cr * sp * sy, cr * sp * cy + sr * cp * sy,
                            cr * cp * sy - sr * sp * cy, cr * cp * cy + sr * sp * sy])
