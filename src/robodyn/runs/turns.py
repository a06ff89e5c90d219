"""Continuous joints' recorded angles made to count turns.

A continuous joint's angle is defined modulo 2π, and many drivers publish it wrapped into
(−π, π]: a joint turning steadily then jumps by about 2π between two samples. Pinocchio
stores the angle as (cos, sin), so the pose is the same either way, but derivatives taken
from the samples are not: one wrap at 100 Hz reads as ~600 rad/s and ~60,000 rad/s², and
τ near it is wrong. A step of more than π between consecutive samples of a continuous
joint is taken as a wrap, the shorter way round (the angle `pin.difference` gives), and
the samples after it are shifted by whole turns (as `numpy.unwrap` does); samples without a wrap
before them keep their values bit for bit.
"""

from __future__ import annotations

import math

import numpy as np

TURN = 2 * math.pi


def count_turns(q: np.ndarray, continuous: np.ndarray, previous: np.ndarray | None = None
                ) -> tuple[np.ndarray, np.ndarray]:
    """q with its continuous joints' columns unwrapped, and the wraps found per column.

    Args:
        q: positions (N, n) [rad] or [m].
        continuous: (n,) bool, which columns are continuous joints' angles [rad].
        previous: the row before q's first, already unwrapped (a file read in chunks),
            or None.

    Returns:
        (q unwrapped (N, n), the steps shifted by turns per column (n,), int; with
        `previous`, the first row's shift onto it counts as one).
    """
    wraps = np.zeros(q.shape[1], dtype=np.int64)
    columns = np.flatnonzero(continuous)
    if not columns.size or not len(q):
        return q, wraps
    angles = q[:, columns]
    start = angles[:1] if previous is None else np.asarray(previous)[None, columns]
    with np.errstate(invalid="ignore"):  # a NaN or ∞ is refused later, by its row
        steps = np.diff(angles, axis=0, prepend=start)
        jumps = np.abs(steps) > math.pi
        if not jumps.any():
            return q, wraps
        shift = np.where(jumps, -TURN * np.round(steps / TURN), 0.0)
    out = q.copy()
    out[:, columns] = angles + np.cumsum(shift, axis=0)
    wraps[columns] = jumps.sum(axis=0)
    return out, wraps
