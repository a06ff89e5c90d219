"""runs/windows.py: chunks of a run with their derivatives computed on overlapping
windows, held against one whole-file `derive` (the property the module promises), against
closed forms (a quadratic's exact differences), and against the rows it was given."""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from robodyn.runs.derivatives import GRADIENT_CONTEXT, Derivation, derive
from robodyn.runs.windows import Chunk, concatenate, context_rows, derived_chunks


def _run(rng: np.random.Generator, rows: int = 60, joints: int = 2):  # type: ignore[no-untyped-def]
    """Uneven times [s] (jittered 10 ms steps) and smooth positions of `joints` joints."""
    t = np.cumsum(0.01 * (1 + 0.3 * rng.uniform(-1, 1, rows)))
    q = np.column_stack([np.sin((i + 1) * 3 * t) + 0.2 * t ** 3 for i in range(joints)])
    return t, q


def _pieces(t: np.ndarray, arrays: dict[str, np.ndarray], sizes: list[int]):  # type: ignore[no-untyped-def]
    """The rows cut into consecutive pieces of `sizes` (the rest as one last piece)."""
    edges = np.cumsum([0, *sizes])
    edges = [int(e) for e in edges if e < len(t)] + [len(t)]
    for start, stop in itertools.pairwise(edges):
        yield t[start:stop], {key: value[start:stop] for key, value in arrays.items()}


def _joined(chunks: list[Chunk], field: str) -> np.ndarray:
    return np.concatenate([getattr(chunk, field) for chunk in chunks])


def test_context_rows_follow_the_method():
    """numpy.gradient needs GRADIENT_CONTEXT rows each side; a fit of s samples s − 1,
    and never fewer than 1."""
    assert context_rows(Derivation("gradient")) == GRADIENT_CONTEXT == 3
    assert context_rows(Derivation("savgol", samples=11)) == 10
    assert context_rows(Derivation("savgol", samples=1)) == 1
    assert context_rows(Derivation("savgol", samples=0)) == 1


@pytest.mark.parametrize("how", [Derivation("gradient"), Derivation("savgol", samples=9)],
                         ids=["gradient", "savgol"])
@pytest.mark.parametrize("sizes", [[60], [1] * 60, [7, 2, 13, 1, 1, 30], [25, 25]],
                         ids=["whole", "rows", "ragged", "halves"])
def test_chunked_derivatives_are_the_whole_files(rng, how, sizes):
    """Whatever the piece sizes, the chunks' q̇ and q̈ are `derive` on the whole run (bit
    for bit by differences, to rounding by fits), and their rows are the run's in order."""
    t, q = _run(rng)
    chunks = list(derived_chunks(_pieces(t, {"q": q}, sizes), how))
    qd, qdd = derive(t, q, None, None, how)
    np.testing.assert_array_equal(_joined(chunks, "t"), t)
    np.testing.assert_array_equal(_joined(chunks, "q"), q)
    if how.method == "gradient":  # the same formulas on the same rows: bit for bit
        np.testing.assert_array_equal(_joined(chunks, "qd"), qd)
        np.testing.assert_array_equal(_joined(chunks, "qdd"), qdd)
    else:  # the fits' sums are accumulated over other blocks: to rounding
        np.testing.assert_allclose(_joined(chunks, "qd"), qd, rtol=1e-12, atol=1e-11)
        np.testing.assert_allclose(_joined(chunks, "qdd"), qdd, rtol=1e-12, atol=1e-9)
    assert all(chunk.tau is None and chunk.base is None for chunk in chunks)


def test_a_quadratic_is_differentiated_exactly_across_chunk_edges(rng):
    """q = 3t² − t on uneven steps, read one row at a time: q̇ = 6t − 1 and q̈ = 6 at every
    row, the chunks' edges included (second-order differences are exact for it)."""
    t, _ = _run(rng, rows=40, joints=1)
    q = (3 * t ** 2 - t)[:, None]
    chunks = list(derived_chunks(_pieces(t, {"q": q}, [1] * 40), Derivation("gradient")))
    np.testing.assert_allclose(_joined(chunks, "qd")[:, 0], 6 * t - 1, rtol=0, atol=1e-9)
    np.testing.assert_allclose(_joined(chunks, "qdd")[:, 0], 6.0, rtol=0, atol=1e-6)


def test_small_pieces_are_merged_to_hold_the_context():
    """Pieces of one row become chunks of at least the context's rows (the last one may be
    shorter), so a window always has its neighbours."""
    t = np.arange(20) * 0.1
    q = t[:, None] ** 2
    chunks = list(derived_chunks(_pieces(t, {"q": q}, [1] * 20), Derivation("gradient")))
    sizes = [len(chunk.t) for chunk in chunks]
    assert sum(sizes) == 20 and all(size >= GRADIENT_CONTEXT for size in sizes[:-1])
    assert len(chunks) > 1


def test_recorded_derivatives_are_kept_and_only_gaps_derived(rng):
    """Velocities and accelerations the run gives are passed on untouched (the same
    arrays when nothing is missing); NaN cells are filled with the whole run's values."""
    t, q = _run(rng, rows=30)
    qd_given, qdd_given = rng.normal(size=q.shape), rng.normal(size=q.shape)
    arrays = {"q": q, "qd": qd_given, "qdd": qdd_given}
    (chunk,) = derived_chunks(iter([(t, arrays)]), Derivation("gradient"))
    assert chunk.qd is qd_given and chunk.qdd is qdd_given
    holed = qd_given.copy()
    holed[5:9, 1] = np.nan
    arrays = {"q": q, "qd": holed, "qdd": np.full_like(q, np.nan)}
    chunks = list(derived_chunks(_pieces(t, arrays, [4, 4, 4]), Derivation("gradient")))
    qd, qdd = derive(t, q, holed, np.full_like(q, np.nan), Derivation("gradient"))
    got = _joined(chunks, "qd")
    np.testing.assert_array_equal(np.delete(got, np.s_[5:9], axis=0),
                                  np.delete(qd_given, np.s_[5:9], axis=0))
    np.testing.assert_allclose(got, qd, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(_joined(chunks, "qdd"), qdd, rtol=1e-12, atol=1e-9)


def test_measured_torques_ride_along_and_the_base_is_differentiated(rng):
    """τ rows pass through unchanged; a floating base's poses get their first and second
    derivatives, component by component, as a whole-file `derive` gives them."""
    t, q = _run(rng, rows=30)
    tau = rng.normal(size=q.shape)
    base = np.column_stack([t ** 2, np.sin(t), t, *(np.zeros((4, 30)))])
    base[:, 6] = 1.0
    how = Derivation("gradient")
    pieces = _pieces(t, {"q": q, "qd": q * 0, "qdd": q * 0, "tau": tau, "base": base},
                     [5, 11, 3])
    chunks = list(derived_chunks(pieces, how))
    rate, rate2 = derive(t, base, None, None, how)
    np.testing.assert_array_equal(_joined(chunks, "tau"), tau)
    np.testing.assert_array_equal(_joined(chunks, "base"), base)
    np.testing.assert_allclose(_joined(chunks, "base_rate"), rate, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(_joined(chunks, "base_rate2"), rate2, rtol=1e-12, atol=1e-9)
    np.testing.assert_allclose(_joined(chunks, "base_rate")[:, 0], 2 * t, atol=1e-9)
    np.testing.assert_array_equal(_joined(chunks, "qd"), q * 0)  # given, not derived


def test_no_pieces_give_no_chunks():
    """An empty run yields nothing."""
    assert list(derived_chunks(iter([]), Derivation("gradient"))) == []


def test_concatenate_joins_every_array_in_order():
    """One piece is returned as it is; several are joined row-wise, key by key."""
    one = (np.array([0.0]), {"q": np.array([[1.0, 2.0]])})
    assert concatenate([one]) is one
    two = (np.array([1.0, 2.0]), {"q": np.array([[3.0, 4.0], [5.0, 6.0]])})
    t, arrays = concatenate([one, two])
    np.testing.assert_array_equal(t, [0.0, 1.0, 2.0])
    np.testing.assert_array_equal(arrays["q"], [[1, 2], [3, 4], [5, 6]])
    assert list(arrays) == ["q"]
