"""Continuous joints' recorded angles made to count turns: wraps found and shifted by
whole turns, other columns and unwrapped stretches kept bit for bit, chunks joined."""

from __future__ import annotations

import math

import numpy as np
import pytest

from robodyn.runs.turns import count_turns

CONTINUOUS = np.array([True, False])


def _wrapped(angle: np.ndarray) -> np.ndarray:
    return (angle + math.pi) % (2 * math.pi) - math.pi


def test_wraps_are_counted_and_shifted_by_whole_turns():
    """A joint turning at −4 rad/s, wrapped into [−π, π): the turns come back (to
    rounding), the wraps are counted, and a revolute column wrapped alike is left alone."""
    t = np.arange(300) * 0.01
    angle = -4.0 * t - 1.0
    q = np.column_stack([_wrapped(angle), _wrapped(angle)])
    out, wraps = count_turns(q, CONTINUOUS)
    np.testing.assert_allclose(out[:, 0], angle, atol=1e-12)
    assert wraps.tolist() == [2, 0]
    np.testing.assert_array_equal(out[:, 1], q[:, 1])


def test_no_wrap_changes_nothing():
    """Steps of at most π are motion: the same array back, no wraps."""
    q = np.column_stack([np.linspace(0, 3, 4), np.zeros(4)])  # steps of 1 rad
    out, wraps = count_turns(q, CONTINUOUS)
    assert out is q and wraps.tolist() == [0, 0]


@pytest.mark.parametrize("cut", [1, 50, 136, 137, 299])
def test_chunks_joined_by_the_previous_row_give_the_whole_runs_turns(cut):
    """Unwrapping in two chunks, the second from the first's last unwrapped row, gives
    the whole run's angles, a wrap at the cut included."""
    angle = -4.0 * np.arange(300) * 0.01 - 1.0
    q = np.column_stack([_wrapped(angle), np.zeros(300)])
    first, _ = count_turns(q[:cut], CONTINUOUS)
    second, _ = count_turns(q[cut:], CONTINUOUS, first[-1])
    np.testing.assert_allclose(np.concatenate([first, second])[:, 0], angle, atol=1e-12)


def test_a_nan_stays_where_it_is():
    """A NaN angle (refused later, by its row) does not spread to the samples after it."""
    q = np.array([[3.0, 0.0], [np.nan, 0.0], [-3.0, 0.0], [-2.9, 0.0]])
    out, _ = count_turns(q, CONTINUOUS)
    assert np.isnan(out[1, 0]) and np.isfinite(out[[0, 2, 3], 0]).all()
