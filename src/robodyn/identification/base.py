"""Base parameters: the combinations of x that torques determine, by QR with pivoting.

The structure comes from the model alone: the regressor of random states (uniform within
the joint limits, normal velocities and accelerations) with each column scaled by its
parameter's size, factored by `scipy.linalg.qr(pivoting=True)`; the columns whose pivot
is above 1e-8 of the first are independent (B), every other one (D) is an exact
combination of them, Y_D = Y_B β, so the torques see x only through x_B + β x_D.

A run sees less than the model: joints it holds (not logged: held still) move in none
of its states, and joints whose torque it does not measure give no rows. The structure
of a run is therefore taken from random states that hold those joints where the run holds
them (q̇ = q̈ = 0) and from the measured joints' rows only: what only the held joints'
motion or the unmeasured rows carry (their friction, armature, offsets; the fingers'
own motion) is then a zero column, dependent with β = 0, in no base parameter; the
bodies they carry merge, at the held position, with the body that carries them.

A run determines less than the structure allows when it moves too little: its own
weighted regressor on the base columns gives each base parameter a standard error;
one larger than the parameter's size is not determined by the run.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from itertools import pairwise

import numpy as np

from robodyn.identification.regressor import Layout, regressor
from robodyn.model import RobotModel

RANK_TOLERANCE = 1e-8  # a pivot below this share of the first: a dependent column
STRUCTURE_SAMPLES = 60  # at least this many random states for the structure
NULL_SHARE = 1e-14  # an eigenvalue of the normal matrix below this share of the largest
UNSEEN_SHARE = 1e-6  # a base parameter with this much of its weight in such a direction


@dataclass(frozen=True)
class BaseSet:
    """The base parameters of a layout.

    Attributes:
        independent: columns B (pivot order); dependent: columns D.
        beta: (|B|, |D|): the base parameters are x_B + beta @ x_D.
    """

    independent: np.ndarray
    dependent: np.ndarray
    beta: np.ndarray

    def values(self, x: np.ndarray) -> np.ndarray:
        """The base parameters of a full parameter vector."""
        return x[self.independent] + self.beta @ x[self.dependent]

    def describe(self, names: tuple[str, ...] | list[str], j: int) -> str:
        """Base parameter j in words: "Izz:shoulder_link + armature:shoulder_pan"."""
        words = [names[self.independent[j]]]
        for coefficient, d in zip(self.beta[j], self.dependent, strict=True):
            if abs(coefficient) > 1e-9:
                size = abs(coefficient)
                factor = "" if abs(size - 1) < 1e-9 else f"{size:.4g}·"
                words.append(f"{'-' if coefficient < 0 else '+'} {factor}{names[d]}")
        return " ".join(words)


def structure(robot: RobotModel, where: Layout, scale: np.ndarray, seed: int = 0, *,
              held: Mapping[int, np.ndarray] | None = None,
              measured: np.ndarray | None = None) -> BaseSet:
    """The base set of a model, from random states (deterministic for a seed).

    Args:
        scale: each column's parameter size.
        held: user joint index → the positions a run holds it at [rad] or [m]: in every
            state the joint sits at one of them, at rest (default: none held).
        measured: per user joint, whether its rows count (default: all).
    """
    from scipy.linalg import qr, solve_triangular

    rng = np.random.default_rng(seed)
    n = len(robot.joints)
    rows = np.ones(n, dtype=bool) if measured is None else np.asarray(measured, dtype=bool)
    lower = np.array([-np.pi if j.lower is None else j.lower for j in robot.joints])
    upper = np.array([np.pi if j.upper is None else j.upper for j in robot.joints])
    count = max(STRUCTURE_SAMPLES, 8 * where.size // max(int(rows.sum()), 1))
    q = lower + (upper - lower) * rng.random((count, n))
    qd, qdd = rng.normal(size=(count, n)), rng.normal(size=(count, n))
    qd[::7] = 0.0  # some states at rest, so Coulomb columns are not all ±1
    for j, positions in (held or {}).items():
        q[:, j] = rng.choice(np.asarray(positions, dtype=float), count)
        qd[:, j] = qdd[:, j] = 0.0
    Y = regressor(robot, where, q, qd, qdd)[:, rows, :].reshape(-1, where.size) * scale
    _, R, pivots = qr(Y, mode="economic", pivoting=True)
    diagonal = np.abs(np.diag(R))
    rank = int(np.sum(diagonal > RANK_TOLERANCE * diagonal[0]))
    independent, dependent = pivots[:rank], pivots[rank:]
    scaled = solve_triangular(R[:rank, :rank], R[:rank, rank:])
    beta = scaled * scale[independent][:, None] / scale[dependent][None, :]
    beta[np.abs(beta) < 1e-10 * max(1.0, float(np.abs(beta).max(initial=0)))] = 0.0
    return BaseSet(np.asarray(independent), np.asarray(dependent), beta)


@dataclass(frozen=True)
class Determined:
    """What a run determines of the base parameters.

    Attributes:
        estimate: the weighted least-squares base parameters.
        standard_error: their standard errors (from the per-joint noise).
        determined: per base parameter, whether its standard error is below its size.
        condition: the condition number of the weighted base regressor, columns scaled
            by the parameters' sizes, over the directions the run sees (eigenvalues of
            its normal matrix above `NULL_SHARE` of the largest).
    """

    estimate: np.ndarray
    standard_error: np.ndarray
    determined: np.ndarray
    condition: float


def gram(weighted: np.ndarray, target: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    """YᵀY, Yᵀτ and τᵀτ of a stacked, weighted regressor: all least squares needs
    (one pass over the rows; the rest is P×P)."""
    return weighted.T @ weighted, weighted.T @ target, float(target @ target)


Normal = tuple[np.ndarray, np.ndarray, float]  # YᵀY, Yᵀτ, τᵀτ


def block_grams(Y: np.ndarray, weights: np.ndarray, tau: np.ndarray,
                bounds: np.ndarray) -> list[Normal]:
    """`gram` of each block of samples [bounds[i], bounds[i + 1]) of the regressor
    (N, n, P) with each row times its weight (N, n), without the weighted copy of the
    whole regressor (a block at a time: memory and bandwidth of one block)."""
    out = []
    size = Y.shape[-1]
    for start, end in pairwise(bounds):
        w = weights[start:end]
        rows = (Y[start:end] * w[..., None]).reshape(-1, size)
        out.append(gram(rows, (tau[start:end] * w).ravel()))
    return out


def summed(grams: list[Normal]) -> Normal:
    """The normal equations of the union of blocks: their sum."""
    if not grams:
        raise ValueError("no blocks to sum")
    A = np.sum([g[0] for g in grams], axis=0)
    b = np.sum([g[1] for g in grams], axis=0)
    return A, b, float(sum(g[2] for g in grams))


def determine(normal: tuple[np.ndarray, np.ndarray, float], rows: int, base: BaseSet,
              scale: np.ndarray) -> Determined:
    """Weighted least squares on the base columns, from the normal equations.

    Args:
        normal: `gram` of the regressor with each row times its weight (1/σ) and of the
            measured torques times the same weights.
        rows: the rows (samples × joints) that carry a weight.
        scale: each column's parameter size.
    """
    A, b, tt = normal
    chosen = base.independent
    sizes = scale[chosen]
    Ab = A[np.ix_(chosen, chosen)] * np.outer(sizes, sizes)
    bb = b[chosen] * sizes
    values, vectors = np.linalg.eigh(Ab)
    top = float(values[-1])
    keep = values > NULL_SHARE * top
    condition = float(np.sqrt(top / values[keep][0])) if keep.any() else float("inf")
    inverse = (vectors[:, keep] / values[keep]) @ vectors[:, keep].T
    coefficients = inverse @ bb
    residual = max(tt - 2 * coefficients @ bb + coefficients @ Ab @ coefficients, 0.0)
    variance = residual / max(rows - len(chosen), 1)
    error = np.sqrt(np.maximum(variance * np.diag(inverse), 0.0))
    # a base parameter with a share in a direction the run does not see: not determined
    unseen = np.sum(vectors[:, ~keep] ** 2, axis=1) > UNSEEN_SHARE
    error = np.where(unseen, np.inf, error)
    return Determined(coefficients * sizes, error * sizes, error < 1.0, condition)
