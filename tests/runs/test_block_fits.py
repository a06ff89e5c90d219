"""Shared-sum local polynomial fits against numpy.polyfit of each window on its own,
polynomials they must reproduce exactly, and their helper sums against plain numpy."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robodyn.runs import block_fits as B


def _uneven(rng: np.random.Generator, n: int) -> np.ndarray:
    """n increasing times, steps 1 ms ± 40 %."""
    return np.cumsum(rng.uniform(0.6e-3, 1.4e-3, n))


def _starts(n: int, samples: int) -> np.ndarray:
    """Each sample's window, centred and kept within the run."""
    return np.clip(np.arange(n) - samples // 2, 0, n - samples)


def _polyfit(t, y, centres, starts, samples, order):  # type: ignore[no-untyped-def]
    """The reference: per centre and column, numpy.polyfit of its window, its
    derivatives evaluated at the centre."""
    out = np.empty((2, len(centres), y.shape[1]))
    for c, i in enumerate(centres):
        window = slice(starts[i], starts[i] + samples)
        x = t[window] - t[i]
        for k in range(y.shape[1]):
            poly = np.polynomial.Polynomial.fit(x, y[window, k], order)
            out[0, c, k] = poly.deriv(1)(0.0)
            out[1, c, k] = poly.deriv(2)(0.0)
    return out


@pytest.mark.parametrize(("samples", "order"), [(9, 2), (21, 3), (41, 4)])
def test_fits_equal_each_windows_own_polyfit(rng, samples, order):
    """Noisy data on uneven steps: every centre's first and second derivative is the
    one of its window's own least-squares polynomial (the ends included)."""
    n = 300
    t = _uneven(rng, n)
    y = np.column_stack([np.sin(7 * t), np.cos(3 * t)]) + rng.normal(0, 1e-3, (n, 2))
    centres = np.arange(n)
    got = B.block_fits(t, y, centres, _starts(n, samples), samples, order)
    want = _polyfit(t, y, centres, _starts(n, samples), samples, order)
    scale = np.abs(want).max(axis=1, keepdims=True)
    np.testing.assert_allclose(got, want, rtol=0, atol=1e-7 * scale.max())


def test_a_polynomial_of_the_fit_order_is_reproduced_exactly(rng):
    """y = 3 − 2t + 5t² − t³ + t⁴/2 (t around 1 s), order 4: y′ and y″ at every centre
    are the closed forms."""
    n, samples = 200, 17
    t = 1.0 + _uneven(rng, n)
    y = (3 - 2 * t + 5 * t**2 - t**3 + 0.5 * t**4)[:, None]
    got = B.block_fits(t, y, np.arange(n), _starts(n, samples), samples, 4)
    np.testing.assert_allclose(got[0, :, 0], -2 + 10 * t - 3 * t**2 + 2 * t**3, rtol=1e-8)
    np.testing.assert_allclose(got[1, :, 0], 10 - 6 * t + 6 * t**2, rtol=1e-7)


def test_some_centres_and_small_batches_change_nothing(rng, monkeypatch):
    """Fitting a subset of centres gives their rows of the full fit; so does fitting
    the blocks a few at a time (a small batch)."""
    n, samples = 400, 33
    t = _uneven(rng, n)
    y = np.sin(5 * t)[:, None] + rng.normal(0, 1e-4, (n, 1))
    starts = _starts(n, samples)
    full = B.block_fits(t, y, np.arange(n), starts, samples, 3)
    some = np.array([0, 5, 120, 121, 250, 399])
    np.testing.assert_allclose(B.block_fits(t, y, some, starts, samples, 3), full[:, some],
                               rtol=1e-10, atol=1e-10)
    monkeypatch.setattr(B, "_BATCH", 1)
    np.testing.assert_allclose(B.block_fits(t, y, np.arange(n), starts, samples, 3), full,
                               rtol=1e-10, atol=1e-10)


def test_shift_is_the_binomial_change_of_basis(rng):
    """Σ z^m for z = (u − s)·r equals `_shift`'s matrices applied to the Σ u^r."""
    u = rng.uniform(-1, 1, 50)
    shift, ratio = np.array([0.1, -0.3]), np.array([1.2, 0.9])
    degree = 5
    matrices = B._shift(shift, ratio, degree)
    sums_u = np.array([(u**r).sum() for r in range(degree + 1)])
    for c in range(2):
        z = (u - shift[c]) * ratio[c]
        np.testing.assert_allclose(matrices[:, :, c] @ sums_u,
                                   [(z**m).sum() for m in range(degree + 1)], rtol=1e-12)
    assert matrices[3, 1, 0] == pytest.approx(math.comb(3, 1) * 0.1**2 * 1.2**3)


def test_helper_sums_are_plain_sums(rng):
    """`_pairwise` is the sum along the first axis (odd counts too); `_ends` at j is
    before[j:] summed plus after[:j]; `_powers` stacks x⁰ … x^d."""
    for count in (1, 2, 7, 64):
        terms = rng.normal(size=(count, 3))
        np.testing.assert_allclose(B._pairwise(terms), terms.sum(axis=0), rtol=1e-13)
    before, after = rng.normal(size=(4, 2)), rng.normal(size=(4, 2))
    ends = B._ends(before, after)
    for j in range(5):
        np.testing.assert_allclose(ends[j], before[j:].sum(axis=0) + after[:j].sum(axis=0),
                                   rtol=1e-13, atol=1e-15)
    x = np.array([0.5, -2.0])
    np.testing.assert_array_equal(B._powers(x, 3), np.stack([x**0, x, x**2, x**3], axis=-1))
