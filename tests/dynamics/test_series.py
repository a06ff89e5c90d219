"""Series: τ(t), q̇(t) and power kept for plots, decimated in bounded memory."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import robodyn
from robodyn.dynamics.series import Series


def feed(series: Series, t: np.ndarray, qd: np.ndarray, tau: np.ndarray,
         chunk: int) -> None:
    for start in range(0, len(t), chunk):
        end = start + chunk
        series.add(t[start:end], qd[start:end], tau[start:end])


def test_short_runs_are_kept_exactly(rng):
    """Up to `points` rows, every row is its own bucket: the series is the data."""
    t = np.linspace(0, 1, 50)
    qd, tau = rng.normal(size=(2, 50, 3))
    series = Series(["a", "b", "c"], points=64)
    feed(series, t, qd, tau, 7)
    low, high = series.band("tau")
    assert series.exact and np.array_equal(series.time, t)
    assert np.array_equal(low, tau) and np.array_equal(high, tau)
    assert np.array_equal(series.band("power")[0], tau * qd)


@settings(max_examples=40, deadline=None)
@given(rows=st.integers(1, 5000), chunk=st.integers(1, 700), points=st.integers(1, 200))
def test_long_runs_stay_bounded_and_keep_every_peak(rows, chunk, points):
    """Any length and chunking: at most 2·points + 1 buckets, the extremes of every
    quantity are kept, the buckets cover the run in order and each band holds its rows."""
    generator = np.random.default_rng(rows * 7919 + chunk)
    t = np.cumsum(generator.uniform(0.001, 0.01, rows))
    qd, tau = generator.normal(size=(2, rows, 2))
    series = Series(["a", "b"], points=points)
    feed(series, t, qd, tau, chunk)
    assert series.rows == rows and len(series.time) <= 2 * points + 1
    for name, values in (("tau", tau), ("qd", qd), ("power", tau * qd)):
        low, high = series.band(name)
        assert np.array_equal(high.max(axis=0), values.max(axis=0))
        assert np.array_equal(low.min(axis=0), values.min(axis=0))
        assert (low <= high).all()
    assert (np.diff(series.time) > 0).all()
    assert series.time[0] >= t[0] and series.time[-1] <= t[-1]


def test_points_must_be_positive():
    """A series of no points is refused."""
    with pytest.raises(ValueError, match="at least 1"):
        Series(["a"], points=0)


def test_inverse_trajectory_keeps_the_series_it_summarises(tmp_path):
    """The API's series=N gives τ(t) whose peak is the summary's, with q̇ and power."""
    t = np.linspace(0, 2, 4001)
    path = tmp_path / "swing.csv"
    path.write_text("t,q_pivot\n" + "".join(f"{a:.17g},{np.sin(3 * a):.17g}\n" for a in t))
    result = robodyn.load("pendulum").inverse_trajectory(str(path), series=100)
    series = result.series
    assert series.rows == 4001 and not series.exact and len(series.time) <= 201
    low, high = series.band("tau")
    assert max(abs(low.min()), high.max()) == pytest.approx(result["peak_tau"][0], rel=1e-12)
    assert np.abs(series.band("qd")[1]).max() == pytest.approx(result["peak_qd"][0], rel=1e-12)
    assert robodyn.load("pendulum").inverse_trajectory(str(path)).series is None
