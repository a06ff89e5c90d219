"""Derivatives of sampled positions: Savitzky–Golay fits and numpy.gradient, whole or in
chunks, against closed forms and the published Savitzky–Golay weights."""

from __future__ import annotations

import numpy as np
import pytest
from click.testing import CliRunner
from hypothesis import given, settings
from hypothesis import strategies as st

from robodyn.api import load
from robodyn.cli import cli
from robodyn.runs import tables as trajectory
from robodyn.runs.derivatives import Derivation, derive, local_fit, window_samples
from robodyn.runs.tables import open_chunks, read_layout


def signal(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """0.8 sin(π t) + 0.3 sin(4π t) and its exact derivatives."""
    w, a = np.pi * np.array([1.0, 4.0]), np.array([0.8, 0.3])
    arg = np.outer(t, w)
    return np.sin(arg) @ a, (np.cos(arg) * w) @ a, -(np.sin(arg) * w**2) @ a


@pytest.mark.parametrize(("order", "first_weights", "second_weights"), [
    (2, np.array([-2, -1, 0, 1, 2]) / 10, np.array([2, -1, -2, -1, 2]) / 7),
    (3, np.array([1, -8, 0, 8, -1]) / 12, np.array([2, -1, -2, -1, 2]) / 7),
])
def test_interior_weights_are_savitzky_and_golays(order, first_weights, second_weights):
    """Fits over 5 samples give the weights of Savitzky and Golay's 1964 tables (over h
    and h²): quadratic and cubic."""
    h = 0.01
    t = np.arange(5) * h
    for k in range(5):
        impulse = np.zeros((5, 1))
        impulse[k] = 1.0
        first, second = local_fit(t, impulse, 5, order)
        assert first[2, 0] == pytest.approx(first_weights[k] / h, rel=1e-12, abs=1e-9)
        assert second[2, 0] == pytest.approx(second_weights[k] / h**2, rel=1e-12)


@pytest.mark.parametrize("uneven", [False, True])
def test_quartics_are_exact_at_every_sample(uneven: bool) -> None:
    """A degree-4 polynomial's derivatives come out exact, ends and uneven steps included."""
    rng = np.random.default_rng(2)
    t = np.sort(rng.uniform(0, 1, 400)) if uneven else np.linspace(0, 1, 400)
    q = (2 - t + 3 * t**2 - 0.5 * t**4)[:, None]
    first, second = local_fit(t, q, 15, 4)
    np.testing.assert_allclose(first[:, 0], -1 + 6 * t - 2 * t**3, atol=1e-7)
    np.testing.assert_allclose(second[:, 0], 6 - 6 * t**2, atol=1e-5)


def test_agrees_with_scipy_savgol_filter() -> None:
    """Uniform steps: scipy.signal.savgol_filter(mode='interp') gives the same values."""
    savgol = pytest.importorskip("scipy.signal").savgol_filter
    t = np.arange(1000) * 1e-3
    q = np.random.default_rng(0).normal(size=(1000, 3))
    first, second = local_fit(t, q, 51, 4)
    for derivative, ours in ((1, first), (2, second)):
        theirs = savgol(q, 51, 4, deriv=derivative, delta=1e-3, axis=0, mode="interp")
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-9 * np.abs(theirs).max())


def _polyfit_derivatives(t: np.ndarray, y: np.ndarray, samples: int, order: int
                         ) -> tuple[np.ndarray, np.ndarray]:
    """The straightforward formulation: per sample, numpy.polyfit (an SVD least squares)
    of degree `order` over its window (centred, shifted inwards at the ends), in times
    less the sample's own scaled by the window's largest offset, differentiated at 0; of
    the values less the sample's own (exact for neighbours, and no rounding of a large
    offset in the fit)."""
    first, second = np.empty_like(y), np.empty_like(y)
    for i in range(len(t)):
        start = min(max(i - samples // 2, 0), len(t) - samples)
        x = t[start:start + samples] - t[i]
        scale = np.abs(x).max()
        coefficients = np.polyfit(x / scale, y[start:start + samples] - y[i], order)
        first[i] = coefficients[-2] / scale
        second[i] = 2 * coefficients[-3] / scale**2
    return first, second


@pytest.mark.parametrize(("samples", "order"), [(5, 2), (7, 3), (9, 4), (15, 4), (31, 3),
                                                (51, 4), (101, 5)])
def test_uneven_fits_equal_per_sample_polyfits(samples: int, order: int) -> None:
    """Jittered steps (0.3–3 ms, no two windows alike): every sample, ends included,
    gets numpy.polyfit's derivatives of its own window, to 1e-11 of each column's
    largest, for columns far from 0 (an offset of 1e3) and near it."""
    rng = np.random.default_rng(samples * 10 + order)
    t = 5.0 + np.cumsum(rng.uniform(3e-4, 3e-3, 400))
    y = np.column_stack([1e3 + np.sin(7 * t), rng.normal(size=t.size),
                         0.2 * np.cos(40 * t) + 1e-3 * rng.normal(size=t.size)])
    first, second = local_fit(t, y, samples, order)
    expected_first, expected_second = _polyfit_derivatives(t, y, samples, order)
    for ours, theirs in ((first, expected_first), (second, expected_second)):
        np.testing.assert_array_less(np.abs(ours - theirs).max(axis=0),
                                     1e-11 * np.abs(theirs).max(axis=0))


def test_an_uneven_window_sees_only_its_own_samples() -> None:
    """A NaN sample makes NaN exactly the derivatives whose windows hold it; every other
    sample keeps its value to rounding (no sum shared between windows carries it on;
    sample 145 is the one the windows of samples 160–169 are taken relative to), and a
    column held at one value has derivatives of exactly 0."""
    rng = np.random.default_rng(4)
    t = np.cumsum(rng.uniform(5e-4, 2e-3, 300))
    y = np.column_stack([np.sin(3 * t), np.full(t.size, 0.7312)])
    spoilt = y.copy()
    spoilt[145, 0] = np.nan
    samples = 41
    clean, spoilt_fits = np.array(local_fit(t, y, samples, 4)), np.array(
        local_fit(t, spoilt, samples, 4))
    starts = np.clip(np.arange(t.size) - samples // 2, 0, t.size - samples)
    holds = (starts <= 145) & (starts + samples > 145)
    assert np.isnan(spoilt_fits[:, holds, 0]).all()
    for ours, theirs in zip(spoilt_fits[:, ~holds, 0], clean[:, ~holds, 0], strict=True):
        np.testing.assert_allclose(ours, theirs, rtol=0, atol=1e-11 * np.abs(theirs).max())
    assert not clean[:, :, 1].any() and not spoilt_fits[:, :, 1].any()


def test_smoothing_beats_plain_differences_on_noisy_data() -> None:
    """1 kHz positions with 1e-4 rad of noise: q̈ by SG order 4 over 0.05 s is within
    1 rad/s² RMS, plain differences twice are off by tens."""
    t = np.arange(5001) * 1e-3
    q, qd, qdd = signal(t)
    noisy = (q + np.random.default_rng(3).normal(0, 1e-4, t.size))[:, None]
    how = Derivation("savgol").fixed(t)
    assert how.samples == 51
    smooth_qd, smooth_qdd = derive(t, noisy, None, None, how)
    plain_qd, plain_qdd = derive(t, noisy, None, None, Derivation("gradient"))

    def rms(x: np.ndarray) -> float:
        return float(np.sqrt(np.mean(x**2)))

    assert rms(smooth_qdd[:, 0] - qdd) < 1.0 < 20 < rms(plain_qdd[:, 0] - qdd)
    assert rms(smooth_qd[:, 0] - qd) < rms(plain_qd[:, 0] - qd) / 10


def test_recorded_velocity_is_differentiated_for_the_acceleration() -> None:
    """With q̇ given, q̈ is the fit's derivative of q̇, and q̇ is kept as given."""
    t = np.linspace(0, 2, 801)
    q, qd, qdd = signal(t)
    given_qd = np.column_stack([qd, np.full_like(qd, np.nan)])
    speed, acceleration = derive(t, np.column_stack([q, q]), given_qd, None,
                                 Derivation("savgol", 0.02).fixed(t))
    np.testing.assert_array_equal(speed[:, 0], qd)
    np.testing.assert_allclose(acceleration[:, 0], qdd, atol=2e-3)
    np.testing.assert_allclose(acceleration[10:-10, 1], qdd[10:-10], atol=2e-3)
    np.testing.assert_allclose(acceleration[:, 1], qdd, atol=2e-2)  # the ends: one-sided


def test_window_rules() -> None:
    """The window is odd, from the median step, and at least order + 2 samples."""
    assert window_samples(np.arange(100) * 1e-3, 0.05, 4) == 51
    assert window_samples(np.arange(100) * 2e-3, 0.05, 4) == 25
    assert window_samples(np.arange(100) * 1e-2, 0.05, 4) == 7
    with pytest.raises(ValueError, match="odd"):
        local_fit(np.arange(30.0), np.zeros((30, 1)), 20, 3)
    with pytest.raises(ValueError, match="fewer than the window"):
        local_fit(np.arange(10.0), np.zeros((10, 1)), 11, 3)


def _write(path, t, q):  # type: ignore[no-untyped-def]
    rows = "\n".join(f"{a!r},{b!r},{c!r}" for a, b, c in zip(
        t.tolist(), q[:, 0].tolist(), q[:, 1].tolist(), strict=True))
    path.write_text("t,q_shoulder,q_elbow\n" + rows + "\n")
    return str(path)


@settings(max_examples=30, deadline=None)
@given(rows=st.integers(20, 80), chunk=st.integers(1, 9), seed=st.integers(0, 2**16))
def test_chunked_fits_equal_whole_file_fits(tmp_path_factory, rows, chunk, seed):
    """However the file is cut into chunks, every row gets the whole-file fit's value.

    Steps are ≥ 0.5 ms, so the 9 ms window spans at most 19 samples: 20 rows always fit
    (a shorter file is refused: test_a_run_shorter_than_the_window_is_refused).
    """
    robot = load("two_link_arm").model
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.choice([1e-3, 1e-3, 1e-3, rng.uniform(5e-4, 2e-3)], rows))
    q = rng.normal(size=(rows, 2))
    path = _write(tmp_path_factory.mktemp("fits") / "q.csv", t, q)
    how = Derivation("savgol", 0.009).fixed(t)
    whole_qd, whole_qdd = derive(t, q, None, None, how)
    original = trajectory.CHUNK_ROWS
    trajectory.CHUNK_ROWS = chunk
    try:
        used, chunks = open_chunks(read_layout(path, robot), robot, Derivation("savgol", 0.009))
        got = list(chunks)
    finally:
        trajectory.CHUNK_ROWS = original
    assert used == how
    scale = np.abs(whole_qdd).max()
    np.testing.assert_allclose(np.concatenate([c.qd for c in got]), whole_qd, rtol=0,
                               atol=1e-10 * np.abs(whole_qd).max())
    np.testing.assert_allclose(np.concatenate([c.qdd for c in got]), whole_qdd, rtol=0,
                               atol=1e-10 * scale)


def test_a_run_shorter_than_the_window_is_refused(tmp_path):
    """12 samples 0.7 ms apart cannot fill a 9 ms window: one line naming both, exit 3."""
    t = np.arange(12) * 7e-4
    path = _write(tmp_path / "short.csv", t, np.stack([np.sin(t), np.cos(t)], axis=1))
    result = CliRunner().invoke(cli, ["inverse", "two_link_arm", "--trajectory", path,
                                      "--smooth", "0.009"])
    assert result.exit_code == 3
    assert "12 rows are fewer than the Savitzky–Golay window of 13 samples" in result.output
