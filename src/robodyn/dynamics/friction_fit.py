"""Viscous and Coulomb friction fitted to measured torques, in one pass, bounded memory.

Per joint, τ_meas − τ_rigid = b·q̇ + c·sign(q̇) + e is fitted by ordinary least squares
over the samples moving faster than `MIN_SPEED` (slower, the sign of q̇ is decided by
noise and stiction is not Coulomb friction). b and c are what the URDF's `<dynamics
damping= friction=>` (or a rotor side file's `damping`, `friction`) take.

The residual e of a recorded run is correlated in time (model error varies slowly,
derivatives come from smoothing windows), and the textbook σ̂²(XᵀX)⁻¹ standard errors
are then several times too small. The standard errors here come from blocking
(Flyvbjerg & Petersen 1989) with the automated choice of block size of Jonsson (Phys.
Rev. E 98, 043304, 2018): the influence of every sample on each coefficient is summed
over blocks of 1, 2, 4, … samples; the smallest block size whose block sums show no
lag-1 correlation (a χ² test at 1 %) is taken, and the covariance of neighbouring
blocks is added. On synthetic runs of 10,001 samples (two sets of 600 fits each) the 95 %
intervals (±1.96 SE) covered the true b / c in 95 % / 94–95 % of fits with white
residuals, 94–95 % / 94 % with AR(1) residuals of φ = 0.9, 92–93 % / 94 % with φ = 0.95
(plain OLS errors: ~30 %; Newey–West with 100 lags: 91 %) and 90–93 % / 95–97 % with
φ = 0.99, where a run holds only ~50 independent samples.

Only sums are kept (per block level, per joint: 5×5 moments of the block sums of
w = [x·y, x xᵀ]), so memory does not grow with the length of the run.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

MIN_SPEED = (0.01, 0.001)  # [rad/s] for revolute, [m/s] for prismatic joints
MIN_BLOCKS = 2  # levels with fewer blocks do not take part in the choice
FEW_BLOCKS = 32  # a chosen level with fewer blocks gives rough standard errors
_Z99 = 2.3263478740408408


@dataclass(frozen=True)
class JointFit:
    """The friction fitted for one joint, or why there is none.

    Attributes:
        viscous: b [N·m·s/rad] or [N·s/m]; coulomb: c [N·m] or [N].
        viscous_se, coulomb_se: their standard errors (same units).
        samples: samples used (moving faster than the threshold).
        rms: RMS of the fit's residual [N·m] or [N].
        block: samples per block of the standard errors (1: uncorrelated residuals).
        rough: whether few blocks remained (the residual stays correlated over a long
            share of the run): the standard errors are then rough.
        reason: why there is no fit (too few moving samples), else None.
    """

    viscous: float = math.nan
    coulomb: float = math.nan
    viscous_se: float = math.nan
    coulomb_se: float = math.nan
    samples: int = 0
    rms: float = math.nan
    block: int = 0
    rough: bool = False
    reason: str | None = None


class FrictionFitter:
    """Accumulates, chunk by chunk, what the per-joint friction fit needs.

    Args:
        prismatic: per joint, whether it is prismatic (for the speed threshold).
    """

    def __init__(self, prismatic: list[bool]) -> None:
        self.threshold = np.array([MIN_SPEED[int(p)] for p in prismatic])
        n = len(prismatic)
        self.levels: list[_Level] = []
        self.squares = np.zeros(n)  # Σ y² over the samples used
        self.count = np.zeros(n, dtype=np.int64)
        self.total = 0

    def add(self, qd: np.ndarray, y: np.ndarray) -> None:
        """Fold in rows: velocities (N, n) and residual torques y = τ_meas − τ_rigid."""
        use = np.abs(qd) >= self.threshold
        x1 = np.where(use, qd, 0.0)
        x2 = np.where(use, np.sign(qd), 0.0)
        y = np.where(use, y, 0.0)
        self.squares += (y**2).sum(axis=0)
        self.count += use.sum(axis=0)
        self.total += len(qd)
        w = np.stack([x1 * y, x2 * y, x1 * x1, x1 * x2, x2 * x2], axis=-1)  # (N, n, 5)
        level = 0
        while len(w):
            if level == len(self.levels):
                self.levels.append(_Level(w.shape[1]))
            w = self.levels[level].add(w)
            level += 1

    def result(self) -> list[JointFit]:
        """The fit of every joint, in joint order."""
        return [self._joint(j) for j in range(len(self.threshold))]

    def _joint(self, j: int) -> JointFit:
        if not self.levels or self.count[j] < 10:
            return JointFit(samples=int(self.count[j]), reason=(
                f"{int(self.count[j])} samples move faster than {self.threshold[j]:g}: too "
                "few to fit friction"))
        sums = self.levels[0].sum[j]
        g, h = sums[:2], np.array([[sums[2], sums[3]], [sums[3], sums[4]]])
        if np.linalg.cond(h) > 1e12:
            return JointFit(samples=int(self.count[j]), reason="q̇ and sign(q̇) cannot be "
                            "told apart (the joint moves at one speed)")
        beta = np.linalg.solve(h, g)
        rss = max(float(self.squares[j] - 2 * beta @ g + beta @ h @ beta), 0.0)
        # influence of sample t on β: H⁻¹ x_t e_t = A w_t
        spread = np.array([[1, 0, -beta[0], -beta[1], 0], [0, 1, 0, -beta[0], -beta[1]]])
        influence = np.linalg.solve(h, spread)
        errors = [self._standard_error(j, a) for a in influence]
        block = max(size for _, size, _ in errors)
        return JointFit(float(beta[0]), float(beta[1]), errors[0][0], errors[1][0],
                        int(self.count[j]), math.sqrt(rss / self.count[j]), block,
                        any(rough for *_, rough in errors))

    def _standard_error(self, j: int, a: np.ndarray) -> tuple[float, int, bool]:
        """(SE, block size, rough) of the coefficient whose influence is a·w."""
        stats = []
        for k, level in enumerate(self.levels):
            if level.blocks < MIN_BLOCKS:
                break
            q = float(a @ level.squares[j] @ a)
            r = float(a @ level.lagged[j] @ a)
            stats.append((q, r, level.blocks, 2**k))
        if not stats or stats[0][0] <= 0:
            return 0.0, 1, False
        terms = [blocks * (r / q) ** 2 if q > 0 else 0.0 for q, r, blocks, _ in stats]
        chosen = len(stats) - 1
        for k in range(len(stats)):
            if sum(terms[k:]) <= _chi2_99(len(stats) - k):
                chosen = k
                break
        q, r, blocks, size = stats[chosen]
        variance = max(q + 2 * r, q / 2, 0.0) * self.total / (blocks * size)
        return math.sqrt(variance), size, blocks < FEW_BLOCKS


def _chi2_99(df: int) -> float:
    """The 99 % quantile of χ² with df degrees of freedom (Wilson–Hilferty, ~1 %)."""
    return df * (1 - 2 / (9 * df) + _Z99 * math.sqrt(2 / (9 * df))) ** 3


class _Level:
    """One block size: Σ W Wᵀ and Σ W W_nextᵀ of its complete block sums W, per joint."""

    def __init__(self, n: int) -> None:
        self.sum = np.zeros((n, 5))
        self.squares = np.zeros((n, 5, 5))
        self.lagged = np.zeros((n, 5, 5))
        self.previous: np.ndarray | None = None
        self.carry: np.ndarray | None = None
        self.blocks = 0

    def add(self, w: np.ndarray) -> np.ndarray:
        """Fold in complete blocks (N, n, 5); return the next level's complete blocks."""
        self.sum += w.sum(axis=0)
        by_joint = np.ascontiguousarray(w.transpose(1, 0, 2))  # (n, N, 5): BLAS per joint
        self.squares += by_joint.transpose(0, 2, 1) @ by_joint
        if self.previous is not None:
            self.lagged += self.previous[:, :, None] * w[0][:, None, :]
        self.lagged += by_joint[:, :-1].transpose(0, 2, 1) @ by_joint[:, 1:]
        self.previous = w[-1].copy()
        self.blocks += len(w)
        if self.carry is not None:
            w = np.concatenate([self.carry[None], w])
        pairs = len(w) // 2
        self.carry = w[-1].copy() if len(w) % 2 else None
        return w[0:2 * pairs:2] + w[1:2 * pairs:2]
