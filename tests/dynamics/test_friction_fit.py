"""The viscous + Coulomb friction fit: estimates, standard errors whose 95 % intervals
cover the truth, white and correlated residuals, chunking, and the cases without a fit."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.dynamics.friction_fit import FrictionFitter

B, C, SIGMA = 0.8, 0.3, 0.05
RUNS = 200


def speed(t: np.ndarray) -> np.ndarray:
    """q̇ of a two-sine motion [rad/s]: peak ≈ 6 rad/s, sign changes a few times a second."""
    return 0.8 * np.pi * np.cos(np.pi * t) + 0.6 * np.pi * np.cos(4 * np.pi * t + 1)


def ar1(rng: np.random.Generator, shape: tuple[int, int], phi: float) -> np.ndarray:
    """AR(1) noise of standard deviation SIGMA along axis 0, independent columns."""
    white = rng.normal(0.0, SIGMA, shape)
    if phi == 0.0:
        return white
    out = np.empty(shape)
    out[0] = white[0]
    scale = np.sqrt(1 - phi**2)
    for k in range(1, shape[0]):
        out[k] = phi * out[k - 1] + scale * white[k]
    return out


def fits(qd: np.ndarray, y: np.ndarray, chunk: int = 4096) -> list:
    fitter = FrictionFitter([False] * y.shape[1])
    for start in range(0, len(qd), chunk):
        fitter.add(qd[start:start + chunk], y[start:start + chunk])
    return fitter.result()


@pytest.mark.parametrize("phi", [0.0, 0.9])
def test_95_percent_intervals_cover_the_truth(phi: float) -> None:
    """Over 200 runs of 10,001 samples each, b ± 1.96 SE and c ± 1.96 SE cover the truth
    in 90–99.5 % of the runs (95 % ± 3 binomial σ), for white residuals and for AR(1)
    ones of φ = 0.9 (measured: 94.5 % / 95.5 % and 94.5 % / 98 %)."""
    t = np.arange(10_001) * 1e-3
    qd = np.repeat(speed(t)[:, None], RUNS, axis=1)
    rng = np.random.default_rng(11)
    y = B * qd + C * np.sign(qd) + ar1(rng, qd.shape, phi)
    results = fits(qd, y)
    viscous = np.array([f.viscous for f in results])
    coulomb = np.array([f.coulomb for f in results])
    covered_b = np.mean(np.abs(viscous - B) <= 1.96 * np.array([f.viscous_se for f in results]))
    covered_c = np.mean(np.abs(coulomb - C) <= 1.96 * np.array([f.coulomb_se for f in results]))
    assert 0.90 <= covered_b <= 0.995 and 0.90 <= covered_c <= 0.995, (covered_b, covered_c)
    assert abs(viscous.mean() - B) < 3 * viscous.std() / np.sqrt(RUNS)  # unbiased
    assert abs(coulomb.mean() - C) < 3 * coulomb.std() / np.sqrt(RUNS)


def test_white_residuals_give_the_textbook_errors() -> None:
    """With white residuals the errors are σ √diag((XᵀX)⁻¹), within 10 %, on blocks of 1-2."""
    t = np.arange(10_001) * 1e-3
    qd = speed(t)
    x = np.column_stack([qd, np.sign(qd)])
    textbook = SIGMA * np.sqrt(np.diag(np.linalg.inv(x.T @ x)))
    rng = np.random.default_rng(5)
    y = B * qd + C * np.sign(qd) + rng.normal(0, SIGMA, t.size)
    (fit,) = fits(qd[:, None], y[:, None])
    assert fit.viscous_se == pytest.approx(textbook[0], rel=0.1)
    assert fit.coulomb_se == pytest.approx(textbook[1], rel=0.1)
    assert fit.rms == pytest.approx(SIGMA, rel=0.05)
    assert fit.samples == np.sum(np.abs(qd) >= 0.01) and fit.block <= 2


def test_chunks_change_nothing() -> None:
    """The fit and its errors do not depend on how the run arrives in chunks."""
    t = np.arange(3001) * 1e-3
    qd = speed(t)[:, None]
    y = B * qd + C * np.sign(qd) + ar1(np.random.default_rng(2), qd.shape, 0.8)
    whole = fits(qd, y, chunk=len(t))[0]
    for chunk in (1, 7, 500):
        part = fits(qd, y, chunk=chunk)[0]
        for name in ("viscous", "coulomb", "viscous_se", "coulomb_se", "rms"):
            assert getattr(part, name) == pytest.approx(getattr(whole, name), rel=1e-9)
        assert part.block == whole.block


def test_joints_without_enough_motion_have_no_fit() -> None:
    """A joint at rest, or moving at one speed, gets a reason instead of numbers."""
    qd = np.column_stack([np.zeros(100), np.full(100, 0.5), speed(np.arange(100) * 1e-2)])
    still, steady, moving = fits(qd, np.ones((100, 3)))
    assert "too few to fit friction" in (still.reason or "") and np.isnan(still.viscous)
    assert "cannot be told apart" in (steady.reason or "")
    assert moving.reason is None
