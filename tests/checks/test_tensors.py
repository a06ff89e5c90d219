"""The nearest valid tensor: valid, nearest (KKT certificate), same axes, exact zeros kept."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robodyn.checks.tensors import nearest_valid

TRIANGLES = np.array([[1.0, 1.0, -1.0], [1.0, -1.0, 1.0], [-1.0, 1.0, 1.0]])


def rotation(seed: int) -> np.ndarray:
    """A random rotation matrix."""
    q, r = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    return q * np.sign(np.diag(r))


moments = st.lists(st.floats(min_value=-1.0, max_value=1.0, allow_nan=False), min_size=3,
                   max_size=3).filter(lambda m: max(abs(v) for v in m) > 1e-3)


@settings(max_examples=200)
@given(moments, st.integers(0, 2**31), st.sampled_from([0.0, 1e-3]))
def test_projection_is_valid_and_optimal(values, seed, margin):
    """The result obeys the (slackened) triangle inequalities, and the KKT conditions
    certify it is the nearest such set of moments: x − λ = Σ μᵢ aᵢ with μᵢ ≥ 0 on the
    active constraints only."""
    axes = rotation(seed)
    tensor = axes @ np.diag(values) @ axes.T
    projection = nearest_valid(tensor, margin)
    rows = TRIANGLES - margin
    before, after = np.sort(values), projection.after
    scale = max(abs(before).max(), 1e-300)
    assert np.all(rows @ after >= -1e-9 * scale)
    # KKT: the eigenvalues of the result are the projected moments in the given axes
    moved = axes.T @ projection.tensor @ axes
    x = np.diag(moved)
    assert np.allclose(moved, np.diag(x), atol=1e-9 * scale)
    order = np.argsort(values)
    x, lam = x[order], np.asarray(values)[order]
    active = np.abs(rows @ x) <= 1e-9 * scale
    if not active.any():
        assert np.allclose(x, lam, atol=1e-12 * scale)
        return
    mu, *_ = np.linalg.lstsq(rows[active].T, x - lam, rcond=None)
    assert np.allclose(rows[active].T @ mu, x - lam, atol=1e-9 * scale)
    assert np.all(mu >= -1e-9)


def test_single_violation_moves_each_moment_by_a_third():
    """Short by s on J1 + J2 ≥ J3 alone: each moment moves s/3, the closed form."""
    projection = nearest_valid(np.diag([0.1, 0.2, 0.33]))
    assert projection.after == pytest.approx([0.11, 0.21, 0.32], abs=1e-15)
    assert projection.change == pytest.approx(0.01 / 0.33)


def test_valid_tensor_is_left_exactly_as_it_is():
    """A valid tensor comes back unchanged, bit for bit, with change 0."""
    tensor = rotation(7) @ np.diag([0.2, 0.3, 0.4]) @ rotation(7).T
    projection = nearest_valid(tensor, 1e-3)
    assert np.array_equal(projection.tensor, tensor) and projection.change == 0


def test_diagonal_tensor_stays_diagonal_with_exact_zeros():
    """Products of inertia that are 0 stay exactly 0 (no eigen-decomposition noise)."""
    projection = nearest_valid(np.diag([0.00192, 0.00096, 0.0029]), 1e-3)
    off = projection.tensor[~np.eye(3, dtype=bool)]
    assert np.all(off == 0.0)


def test_principal_axes_are_kept():
    """The valid tensor has the given tensor's principal axes."""
    axes = rotation(3)
    projection = nearest_valid(axes @ np.diag([-0.001, 0.5, 0.52]) @ axes.T, 1e-3)
    assert np.allclose(axes.T @ projection.tensor @ axes,
                       np.diag(projection.after), atol=1e-12)
