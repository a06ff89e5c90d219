"""Uneven-step local polynomial fits from sums shared by neighbouring windows.

`runs.derivatives.local_fit` fits a polynomial to each sample's window; with uneven
steps no two windows have the same weights, and computing each window's normal
equations on its own costs O(N·samples·order). Neighbouring windows share all but a few
samples, so here the sums the normal equations are made of are computed once per block
of neighbouring windows, which makes it O(N·order·k): on a real 20,544-sample, 7-joint
Panda log with 467-sample windows, ~8x less time than the per-window weights (measured
interleaved; tests/runs/test_derivatives.py holds it against per-sample numpy.polyfit).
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
    Σ u^m (m ≤ 2·order) and Σ u^m·y (m ≤ order) are the shared part's sum (pairwise)
    plus short running sums at either end, so every term is a sample of that window,
    added once: no difference of two long sums, no cumulative sum over the run (whose
    t^m would lose a window's digits). The sums are then moved by the binomial theorem
    to the window's own basis z = (t − its middle)/its half-span, in [−1, 1], a shift of
    about half a block (1/8 of the window, so little is lost), where the normal
    equations are well conditioned even at the run's ends, and the polynomial's
    derivatives are evaluated at the centre's z.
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
    rows = np.minimum(first[:, None] + np.arange(block - 1 + samples), len(t) - 1)
    middle = (t[first] + t[last]) / 2
    span = (t[last] - t[first]) / 2
    powers = _powers((t[rows] - middle[:, None]) / span[:, None], 2 * order)  # (2p+1, b, width)
    values = np.moveaxis(y[rows] - y[rows[:, block // 2]][:, None, :], 1, 2)  # (b, k, width)
    begin = starts - first[which]  # 0 … block − 1
    moments = _window_sums(powers, which, begin, block, samples)  # (2p + 1, c)
    products = _window_sums(powers[:order + 1, :, None, :] * values, which, begin, block,
                            samples)  # (p + 1, c, k)
    low, high = t[starts], t[starts + samples - 1]
    half = (high - low) / 2
    shift = ((low + high) / 2 - middle[which]) / span[which]
    ratio = span[which] / half
    moments = _shifted(moments, shift, ratio)
    products = _shifted(products, shift, ratio)
    at = (t[centres] - (low + high) / 2) / half  # the centre's z, in [−1, 1]
    index = np.arange(order + 1)
    gram = np.moveaxis(moments, 0, -1)[:, index[:, None] + index[None, :]]
    rates = np.zeros((len(centres), order + 1, 2))  # d/dz and d²/dz² of z^p at `at`
    for p in range(1, order + 1):
        rates[:, p, 0] = p * at ** (p - 1)
        rates[:, p, 1] = p * (p - 1) * at ** (p - 2) if p >= 2 else 0.0
    fitted = np.einsum("cpd,pck->dck", np.linalg.solve(gram, rates), products)
    fitted[0] /= half[:, None]
    fitted[1] /= (half**2)[:, None]
    return fitted


def _powers(x: np.ndarray, degree: int) -> np.ndarray:
    """x^m for m = 0 … degree, stacked along a new first axis."""
    powers = np.empty((degree + 1, *x.shape))
    powers[0] = 1.0
    for m in range(1, degree + 1):
        np.multiply(powers[m - 1], x, out=powers[m])
    return powers


def _window_sums(terms: np.ndarray, which: np.ndarray, begin: np.ndarray, block: int,
                 samples: int) -> np.ndarray:
    """Sums of terms (…, b, …, width) over each window: positions begin … begin +
    samples − 1 of block `which`, as the part every window of a block holds (block − 1
    … samples − 1, summed pairwise) plus the running sums of the few before and after
    it: (…, c, …), the block axis (1) replaced by the centres'."""
    core = terms[..., block - 1:samples].sum(axis=-1)
    head = np.zeros((*terms.shape[:-1], block))  # head[…, j]: positions j … block − 2
    head[..., :-1] = np.cumsum(terms[..., :block - 1][..., ::-1], axis=-1)[..., ::-1]
    tail = np.zeros_like(head)  # tail[…, j]: positions samples … samples + j − 1
    np.cumsum(terms[..., samples:samples + block - 1], axis=-1, out=tail[..., 1:])
    ends = np.moveaxis(head, -1, 2)[:, which, begin] + np.moveaxis(tail, -1, 2)[:, which, begin]
    return core[:, which] + ends


def _shifted(sums: np.ndarray, shift: np.ndarray, ratio: np.ndarray) -> np.ndarray:
    """Σ z^m·v from Σ u^m·v (m along axis 0, then the centres) for z = (u − shift)·ratio
    (shift, ratio: (c,)), by the binomial theorem: ratio^m Σ_r C(m, r) (−shift)^(m−r)
    Σ u^r·v."""
    tail = (1,) * (sums.ndim - 2)
    away = _powers(-shift, len(sums) - 1).reshape(len(sums), -1, *tail)
    grow = _powers(ratio, len(sums) - 1).reshape(len(sums), -1, *tail)
    out = np.empty_like(sums)
    for m in range(len(sums)):
        total = sums[m].copy()
        for r in range(m - 1, -1, -1):
            total += math.comb(m, r) * away[m - r] * sums[r]
        out[m] = total * grow[m]
    return out
