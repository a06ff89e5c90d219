"""Uneven-step local polynomial fits from sums shared by neighbouring windows.

`runs.derivatives.local_fit` fits a polynomial to each sample's window; with uneven
steps no two windows have the same weights, and computing each window's normal
equations on its own costs O(N·samples·order). Neighbouring windows share all but a few
samples, so here the sums the normal equations are made of are computed once per block
of neighbouring windows, which makes it O(N·order·k): on a real 20,544-sample, 7-joint
Panda log with 467-sample windows, 0.09 s instead of 0.9 s for the per-window weights
(measured interleaved; tests/runs/test_derivatives.py holds it against per-sample
numpy.polyfit).
"""

from __future__ import annotations

import math

import numpy as np

BLOCK_SHARE = 4  # a block of centres sharing sums is 1/4 of a window
_BATCH = 4_000_000  # blocks fitted at once: (order + 1)·(k + 2)·width values each, ~32 MB


def block_fits(t: np.ndarray, y: np.ndarray, centres: np.ndarray, starts: np.ndarray,
               samples: int, order: int) -> np.ndarray:
    """First and second derivatives (2, c, k) at `centres` (ascending indices) of the
    degree-`order` least-squares polynomials through the windows of `samples` samples
    starting at `starts` (N,): times t [s] (N,), values y (N, k), derivatives in y's
    units per s and s².

    The centres are cut into blocks of `samples // BLOCK_SHARE` consecutive samples; the
    windows of a block share all but their first and last few samples. Times are taken
    from the middle of the block's span and scaled by half of it (u in [−1, 1]), values
    less one of the block's samples (the derivatives are the same); each window's sums
    Σ u^m (m ≤ 2·order) and Σ u^m·y (m ≤ order) are the shared part's sum (pairwise,
    or a product of matrices) plus short running sums at either end, so every term is
    a sample of that window, added once: no difference of two long sums, no cumulative
    sum over the run (whose t^m would lose a window's digits). The sums are then moved
    by the binomial theorem to the window's own basis z = (t − its middle)/its
    half-span, in [−1, 1], a shift of about half a block (1/8 of the window, so little
    is lost), where the normal equations are well conditioned even at the run's ends,
    and the polynomial's derivatives are evaluated at the centre's z.
    """
    k = y.shape[1]
    block = max(1, samples // BLOCK_SHARE)
    width = block - 1 + samples  # samples spanned by a block's windows
    owner = centres // block
    blocks = np.unique(owner)
    per = max(1, _BATCH // (width * (order + 1) * (k + 2)))
    out = np.empty((2, len(centres), k))
    for low in range(0, blocks.size, per):
        chosen = blocks[low:low + per]
        lo, hi = np.searchsorted(owner, [chosen[0], chosen[-1] + 1])
        out[:, lo:hi] = _blocks(t, y, centres[lo:hi], np.searchsorted(chosen, owner[lo:hi]),
                                starts[chosen * block], starts[centres[lo:hi]],
                                (block, samples, order))
    return out


def _blocks(t: np.ndarray, y: np.ndarray, centres: np.ndarray, which: np.ndarray,
            first: np.ndarray, starts: np.ndarray, sizes: tuple[int, int, int]
            ) -> np.ndarray:
    """`block_fits` for some blocks: their windows' first samples `first` (b,); the
    centres (c,), each one's block `which` (c,) and window start `starts` (c,)."""
    block, samples, order = sizes
    last = np.minimum(first + block + samples - 2, len(t) - 1)
    rows = np.minimum(np.arange(block - 1 + samples)[:, None] + first, len(t) - 1)  # (width, b)
    middle = (t[first] + t[last]) / 2
    span = (t[last] - t[first]) / 2
    powers = _powers((t[rows] - middle) / span, 2 * order)  # (width, b, 2p + 1)
    values = y[rows] - y[rows[block // 2]]  # (width, b, k)
    begin = starts - first[which]  # 0 … block − 1
    moments = _window_sums(powers, which, begin, block, samples)  # Σ u^m: (c, 2p + 1)
    products = _product_sums(powers[..., :order + 1], values, which, begin, block,
                             samples)  # Σ u^m·y: (c, p + 1, k)
    low, high = t[starts], t[starts + samples - 1]
    half = (high - low) / 2
    to_z = _shift(((low + high) / 2 - middle[which]) / span[which], span[which] / half,
                  2 * order)  # (2p + 1, 2p + 1, c): Σ z^m·v = to_z[m, r]·Σ u^r·v
    moments = np.stack([(to_z[m, :m + 1] * moments.T[:m + 1]).sum(axis=0)
                        for m in range(2 * order + 1)], axis=1)  # Σ z^m: (c, 2p + 1)
    index = np.arange(order + 1)
    gram = moments[:, index[:, None] + index[None, :]]  # (c, p + 1, p + 1)
    at = (t[centres] - (low + high) / 2) / half  # the centre's z, in [−1, 1]
    rates = np.zeros((len(centres), order + 1, 2))  # d/dz and d²/dz² of z^p at `at`
    for p in range(1, order + 1):
        rates[:, p, 0] = p * at ** (p - 1)
        rates[:, p, 1] = p * (p - 1) * at ** (p - 2) if p >= 2 else 0.0
    # the derivatives are rowsᵀ·Σ z^m·y = (to_zᵀ·rows)ᵀ·Σ u^m·y: the k columns' sums are
    # not shifted themselves
    rows = np.linalg.solve(gram, rates)  # (c, p + 1, 2)
    fitted = (rows.transpose(0, 2, 1) @ np.moveaxis(to_z[:order + 1, :order + 1], 2, 0)
              ) @ products
    fitted[:, 0] /= half[:, None]
    fitted[:, 1] /= (half**2)[:, None]
    return np.moveaxis(fitted, 1, 0)  # (2, c, k)


def _powers(x: np.ndarray, degree: int) -> np.ndarray:
    """x^m for m = 0 … degree, stacked along a new last axis."""
    powers = np.empty((*x.shape, degree + 1))
    powers[..., 0] = 1.0
    for m in range(1, degree + 1):
        np.multiply(powers[..., m - 1], x, out=powers[..., m])
    return powers


def _window_sums(terms: np.ndarray, which: np.ndarray, begin: np.ndarray, block: int,
                 samples: int) -> np.ndarray:
    """Sums of terms (width, b, …) over each window: positions begin … begin + samples
    − 1 of block `which`, as the part every window of a block holds (block − 1 …
    samples − 1, summed pairwise) plus the few before and after it (`_ends`): (c, …)."""
    core = _pairwise(terms[block - 1:samples])
    ends = _ends(terms[:block - 1], terms[samples:samples + block - 1])
    return core[which] + ends[begin, which]


def _product_sums(powers: np.ndarray, values: np.ndarray, which: np.ndarray,
                  begin: np.ndarray, block: int, samples: int) -> np.ndarray:
    """`_window_sums` of powers (width, b, m)·values (width, b, k): (c, m, k), the shared
    part as one product of matrices per block (summed as numpy's weights @ y is)."""
    inner = slice(block - 1, samples)
    core = np.einsum("wbm,wbk->bmk", powers[inner], values[inner], optimize=True)
    either = np.r_[0:block - 1, samples:samples + block - 1]  # the positions not shared
    terms = np.einsum("jbm,jbk->jbmk", powers[either], values[either])
    return core[which] + _ends(terms[:block - 1], terms[block - 1:])[begin, which]


def _ends(before: np.ndarray, after: np.ndarray) -> np.ndarray:
    """(block, b, …): at j, the sum of before[j:] and after[:j] (before, after: the
    block − 1 positions ahead of and behind the part a block's windows share), by running
    sums along the leading axis, each step one add over every block."""
    ends = np.zeros((len(before) + 1, *before.shape[1:]))
    for j in range(len(before) - 1, -1, -1):
        np.add(ends[j + 1], before[j], out=ends[j])
    total = np.zeros(before.shape[1:])
    for j in range(len(after)):
        total += after[j]
        ends[j + 1] += total
    return ends


def _pairwise(terms: np.ndarray) -> np.ndarray:
    """The sum along the leading axis by pairwise summation (rounding error ~log₂ of
    the count, as numpy's own sum along a contiguous axis)."""
    while len(terms) > 1:
        pairs = len(terms) // 2
        summed = terms[:pairs] + terms[pairs:2 * pairs]
        terms = np.concatenate([summed, terms[2 * pairs:]]) if len(terms) % 2 else summed
    return terms[0]


def _shift(shift: np.ndarray, ratio: np.ndarray, degree: int) -> np.ndarray:
    """(degree + 1, degree + 1, c): the matrices taking Σ u^r·v (r ≤ degree) to Σ z^m·v
    for z = (u − shift)·ratio (shift, ratio: (c,)), by the binomial theorem:
    ratio^m·C(m, r)·(−shift)^(m−r)."""
    away = _powers(-shift, degree).T  # (degree + 1, c)
    grow = _powers(ratio, degree).T
    out = np.zeros((degree + 1, degree + 1, len(shift)))
    for m in range(degree + 1):
        for r in range(m + 1):
            np.multiply(math.comb(m, r) * away[m - r], grow[m], out=out[m, r])
    return out
