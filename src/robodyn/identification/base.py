"""Base parameters: the combinations of x that torques determine, by QR with pivoting.

The structure comes from the model alone: the regressor of random states (uniform within
the joint limits, normal velocities and accelerations), factored by
`scipy.linalg.qr(pivoting=True)`. The rank decision (`independent_columns`) does not
depend on units: a column whose norm, at its parameter's size, is at most `ZERO_SHARE`
of the largest is zero; of the rest, each scaled to unit norm, as many columns are
independent as pivots exceed `RANK_TOLERANCE` = 1e-4 of |R_00|. Those columns (B) are
the first pivots of the regressor with each column at its parameter's size; every other
one (D) is a combination of them, Y_D ≈ Y_B β (least squares), so the torques see x
only through x_B + β x_D.

The tolerance is chosen from the numbers: a URDF angle rounded to four decimals
(rpy="1.5708" for π/2, 3.7e-6 rad off) turns an exact dependence of xarm7 into a
direction with a unit-norm pivot of 4e-6 (a condition number of 1e6 for any run: no
measurement determines it), while the weakest genuine direction of ir6, panda, ur5 and
xarm7 has a pivot of 2.5e-2 or more; the count equals an SVD rank at the same
tolerance. excite's condition number takes its base columns by the same rule.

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

RANK_TOLERANCE = 1e-4  # a unit-norm column's pivot at most this share of the first: dependent
ZERO_SHARE = 1e-10  # a column at most this share of the largest column norm: a zero column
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
    from scipy.linalg import solve_triangular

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
    Y = regressor(robot, where, q, qd, qdd)[:, rows, :].reshape(-1, where.size)
    R, pivots, rank, factor = independent_columns(Y, scale)
    independent, dependent = pivots[:rank], pivots[rank:]
    scaled = solve_triangular(R[:rank, :rank], R[:rank, rank:])
    beta = scaled * factor[independent][:, None] / factor[dependent][None, :]
    beta[np.abs(beta) < 1e-10 * max(1.0, float(np.abs(beta).max(initial=0)))] = 0.0
    return BaseSet(np.asarray(independent), np.asarray(dependent), beta)


def independent_columns(Y: np.ndarray, scale: np.ndarray | None = None
                        ) -> tuple[np.ndarray, np.ndarray, int, np.ndarray]:
    """The rank decision and the choice of independent columns of a stacked regressor
    (rows, P), by QR with pivoting.

    The decision is scale-free: a column whose norm times its parameter's size (`scale`,
    default 1) is at most `ZERO_SHARE` of the largest such is zero (rounding, not
    signal); the others at unit norm, the rank is the number of pivots with
    |R_ii| > `RANK_TOLERANCE`·|R_00|. The columns: the first `rank` pivots of Y·scale
    (each column at its parameter's size: the best conditioned choice for the fit), kept
    when they pass the same decision at unit norm; else (and without `scale`) the
    unit-norm pivots. One QR of Y; the unit-norm ones are of its R (P × P), rescaled.

    Returns:
        R (P, P) of the columns times `factor`, the pivots (P,), the rank, and `factor`
        (P,): Y[:, p]·factor[p] = (Q R)[:, k] for p = pivots[k].
    """
    from scipy.linalg import qr

    norms = np.linalg.norm(Y, axis=0)
    size = np.ones(Y.shape[1]) if scale is None else np.asarray(scale, dtype=float)
    weighed = norms * size
    zero = weighed <= ZERO_SHARE * float(weighed.max(initial=0.0))
    unit = 1.0 / np.where(zero, 1.0, norms)
    if scale is None:  # the nonzero columns alone, the zero ones last
        kept, dropped = np.flatnonzero(~zero), np.flatnonzero(zero)
        _, R_kept, order = qr(Y[:, kept] * unit[kept], mode="economic", pivoting=True)
        R = np.zeros((R_kept.shape[0], Y.shape[1]))
        R[:, :kept.size] = R_kept
        return R, np.concatenate([kept[order], dropped]), _rank(R_kept), unit
    _, R, pivots = qr(np.where(zero, 0.0, Y * size), mode="economic", pivoting=True)
    M = R * (unit / size)[pivots]  # the R of Y at unit norm, columns in `pivots` order
    _, R_unit, order = qr(M, mode="economic", pivoting=True)
    rank = _rank(R_unit)
    if rank == 0 or _rank(qr(M[:rank, :rank], mode="r", pivoting=True)[0]) == rank:
        return R, np.asarray(pivots), rank, size
    return R_unit, np.asarray(pivots)[order], rank, unit


def _rank(R: np.ndarray) -> int:
    """The pivots of a pivoted QR's R above `RANK_TOLERANCE` of the first (0 if none)."""
    diagonal = np.abs(np.diag(R))
    top = float(diagonal[0]) if diagonal.size else 0.0
    return int(np.sum(diagonal > RANK_TOLERANCE * top)) if top > 0 else 0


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
