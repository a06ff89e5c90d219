"""The nearest physically valid inertia tensor to a slightly broken one.

A tensor about the centre of mass is physical exactly when its principal moments obey
the triangle inequalities J_i + J_j ≥ J_k (which imply J ≥ 0). That set of moments is a
convex cone invariant under permutations, so the nearest valid tensor in the Frobenius
norm keeps the principal axes and moves only the moments, to their Euclidean projection
onto the cone (Lewis 1996, on spectral sets). The cone is three half-spaces, so the
projection is the best of the eight active-set candidates that is feasible.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np

#: rows a with a · (J1, J2, J3) ≥ 0: the three triangle inequalities
_TRIANGLES = np.array([[1.0, 1.0, -1.0], [1.0, -1.0, 1.0], [-1.0, 1.0, 1.0]])


@dataclass(frozen=True)
class Projection:
    """A valid tensor near a given one.

    Attributes:
        tensor: the valid tensor, same axes as the given one [kg·m²].
        before, after: the principal moments, ascending, of the given and the valid
            tensor [kg·m²].
        change: the largest move of a principal moment, relative to the largest moment.
    """

    tensor: np.ndarray
    before: np.ndarray
    after: np.ndarray
    change: float


def nearest_valid(tensor: np.ndarray, margin: float = 0.0) -> Projection:
    """The nearest tensor whose moments obey J_i + J_j − J_k ≥ margin · (J1 + J2 + J3).

    Args:
        tensor: a symmetric 3×3 inertia tensor [kg·m²].
        margin: the slack the result keeps inside the triangle inequalities, relative to
            its trace (0: the boundary, a lamina or a rod, is allowed).

    Returns:
        The projection; entries that the correction moves by less than 1e-12 of the
        largest moment keep their exact value (a diagonal tensor stays diagonal).
    """
    size = float(np.abs(tensor).max())
    if not 0 < size < np.inf:  # the zero tensor is valid; an infinite one has no moments
        moments = np.linalg.eigvalsh(tensor) if size == 0 else np.full(3, np.inf)
        return Projection(tensor.copy(), moments, moments, 0.0)
    # On the tensor over its largest entry: subnormal or huge entries (1e-320, 1e308)
    # would underflow the tolerances below, or overflow the moments, in kg·m².
    moments, axes = np.linalg.eigh(tensor / size)
    rows = _TRIANGLES - margin
    best = None
    for count in range(4):
        for active in itertools.combinations(range(3), count):
            candidate = _onto(moments, rows[list(active)])
            if np.all(rows @ candidate >= -1e-12 * np.abs(moments).max()) and (
                    best is None or np.linalg.norm(candidate - moments)
                    < np.linalg.norm(best - moments)):
                best = candidate
    assert best is not None  # the origin is always feasible
    delta = axes @ np.diag(best - moments) @ axes.T
    scale = np.abs(moments).max()  # > 0: the tensor over its largest entry is not zero
    delta[np.abs(delta) < 1e-12 * scale] = 0.0
    valid = tensor + delta * size
    return Projection(valid, moments * size, np.linalg.eigvalsh(valid),
                      float(np.abs(best - moments).max() / scale))


def _onto(point: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """The projection of `point` onto the subspace where rows · x = 0."""
    if len(rows) == 0:
        return point
    return point - rows.T @ np.linalg.solve(rows @ rows.T, rows @ point)
