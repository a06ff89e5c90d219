"""q̇ and q̈ from sampled positions: finite differences or Savitzky–Golay fits.

Two methods, chosen by `Derivation`:

- ``gradient``: the formulas of `numpy.gradient` (second-order central differences,
  uneven steps allowed; see `gradient` for why not numpy's function), q̇ from q and q̈
  from q̇. Exact for quadratics; it amplifies noise by 1/h²,
  so it suits planned (noise-free) trajectories.
- ``savgol``: around every sample, a polynomial of degree `order` (4) is fitted by least
  squares to the `samples` samples nearest it (a centred window spanning `window`
  seconds, shifted inwards at the two ends of the run) and differentiated at that
  sample's time. The fit is non-causal (it uses samples after t) and has no lag. With
  uniform steps inside a window it is the Savitzky–Golay filter (one set of weights);
  with uneven steps each sample gets its own fit, its normal equations from sums shared
  by neighbouring windows (`runs.block_fits`). q̇ and q̈ come from the positions'
  fit; where a velocity is recorded, q̈ is the first derivative of that velocity's fit.

Each sample's value depends only on the samples of its own window, so a file read in
chunks with half a window of context either side gives the whole-file result.

Kept although scipy has `savgol_filter`: scipy has none for uneven steps (recorded runs
have jitter). Its speed is measured by benchmarks/bag.py (a recorded run of 100,000
messages, its q̈ fitted so); tests/runs/test_derivatives.py holds it against
scipy.signal.savgol_filter on uniform steps.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace

import numpy as np

from robodyn.runs.block_fits import block_fits

DEFAULT_WINDOW = 0.05  # [s]: order 4 over 0.05 s keeps content up to ~5 Hz (docs)
DEFAULT_ORDER = 4
UNIFORM_RTOL = 1e-3  # steps within 0.1 % of a window's mean step use the filter weights
WINDOW_PROBE = 1000  # the window's sample count comes from the median of these first steps
GRADIENT_CONTEXT = 3  # rows either side that q → q̇ → q̈ by numpy.gradient needs
_BATCH = 2_000_000  # window samples fitted at once: (2·order + 1)·8 B each, ~150 MB


@dataclass(frozen=True)
class Derivation:
    """How missing derivatives are computed.

    Attributes:
        method: "gradient" (numpy.gradient), "savgol" (local polynomial fits), or "auto"
            (either, chosen from the data: `runs.window_choice.resolve`, before use).
        window: the span of a Savitzky–Golay window [s].
        order: the degree of its polynomial.
        samples: its sample count (odd), once fixed from the steps; 0 before.
        choice: how the method and window were chosen, in words ("" when given).
    """

    method: str = "gradient"
    window: float = DEFAULT_WINDOW
    order: int = DEFAULT_ORDER
    samples: int = 0
    choice: str = ""

    @property
    def context(self) -> int:
        """Rows of context either side of a chunk that its derivatives need."""
        return GRADIENT_CONTEXT if self.method == "gradient" else self.samples // 2

    def fixed(self, t: np.ndarray) -> Derivation:
        """This derivation with its window's sample count set from times t [s]."""
        if self.method == "gradient":
            return self
        return replace(self, samples=window_samples(t, self.window, self.order))

    def describe(self) -> str:
        """The method in words, for notes."""
        if self.method == "gradient":
            said = ("second-order finite differences (numpy.gradient's formulas; q̈ from "
                    "q̇), no smoothing")
        else:
            said = (f"Savitzky–Golay fits of order {self.order} over {self.samples} "
                    f"samples ({self.window * 1e3:.3g} ms window, centred: non-causal, no "
                    "lag; q̈ from the recorded q̇ where there is one)")
        return f"{said}; {self.choice}" if self.choice else said

    def record(self) -> dict[str, object]:
        """The method as JSON-ready facts."""
        if self.method == "gradient":
            out: dict[str, object] = {"method": "numpy.gradient", "order": 2}
        else:
            out = {"method": "savitzky-golay", "window_s": self.window,
                   "samples": self.samples, "polynomial_order": self.order, "causal": False}
        if self.choice:
            out["choice"] = self.choice
        return out


def window_samples(t: np.ndarray, window: float, order: int) -> int:
    """An odd sample count spanning `window` [s] at the median of the first steps of t,
    at least order + 2 (rounded up to odd)."""
    steps = np.diff(np.asarray(t[:WINDOW_PROBE + 1], dtype=float))
    step = float(np.median(steps)) if steps.size else window
    count = round(window / step) if step > 0 else order + 2
    return max(count | 1, (order + 2) | 1)


def derive(t: np.ndarray, q: np.ndarray, qd: np.ndarray | None, qdd: np.ndarray | None,
           how: Derivation) -> tuple[np.ndarray, np.ndarray]:
    """q̇ and q̈ with their missing (NaN) entries derived from q(t).

    Args:
        t: times [s], increasing, (N,).
        q: positions (N, n) [rad] or [m].
        qd, qdd: given velocities and accelerations (N, n), NaN where missing; None when
            none is given.
        how: the method (a "savgol" one with its sample count fixed).

    Returns:
        (q̇, q̈), each (N, n).
    """
    with np.errstate(all="ignore"):  # absurd values overflow: τ(t) is then refused
        return _derive(t, q, qd, qdd, how)


def _derive(t: np.ndarray, q: np.ndarray, qd: np.ndarray | None, qdd: np.ndarray | None,
            how: Derivation) -> tuple[np.ndarray, np.ndarray]:
    nan = np.full_like(q, np.nan)
    qd = nan if qd is None else qd
    qdd = nan if qdd is None else qdd
    if how.method == "gradient":
        speed = _filled(qd, lambda: gradient(q, t))
        return speed, _filled(qdd, lambda: gradient(speed, t))
    speed, acceleration = qd.copy(), qdd.copy()
    need_qd = np.isnan(qd).any(axis=0)
    need_qdd = np.isnan(qdd).any(axis=0)
    from_q = need_qd
    if from_q.any():
        first, second = local_fit(t, q[:, from_q], how.samples, how.order)
        speed[:, from_q] = np.where(np.isnan(qd[:, from_q]), first, qd[:, from_q])
        acceleration[:, from_q] = np.where(np.isnan(qdd[:, from_q]), second,
                                           qdd[:, from_q])
    from_qd = need_qdd & ~need_qd
    if from_qd.any():
        first, _ = local_fit(t, qd[:, from_qd], how.samples, how.order)
        acceleration[:, from_qd] = np.where(np.isnan(qdd[:, from_qd]), first,
                                            qdd[:, from_qd])
    return speed, acceleration


def gradient(y: np.ndarray, t: np.ndarray) -> np.ndarray:
    """dy/dt (N, n) by second-order differences at any spacing, at the ends too: the
    formulas of `numpy.gradient(y, t, axis=0, edge_order=2)` for unequal steps, written
    on the differences of y, so a constant column has derivative exactly 0 (numpy's
    weights sum to ~1e-16, which Coulomb friction's sign(q̇) turns into ±c on a joint
    held still) and a window of a run gets the whole run's values, bit for bit (numpy
    switches formulas when every step of a window is bitwise equal).
    """
    y = np.asarray(y, dtype=float)
    h = np.diff(np.asarray(t, dtype=float))[:, None]
    d = np.diff(y, axis=0)
    out = np.empty_like(y)
    h1, h2 = h[:-1], h[1:]
    out[1:-1] = (h2 / (h1 * (h1 + h2)) * d[:-1] + h1 / (h2 * (h1 + h2)) * d[1:])
    a, b = h[0], h[1]
    out[0] = (2 * a + b) / (a * (a + b)) * d[0] - a / (b * (a + b)) * d[1]
    a, b = h[-2], h[-1]
    out[-1] = -b / (a * (a + b)) * d[-2] + (2 * b + a) / (b * (a + b)) * d[-1]
    return out


def _filled(given: np.ndarray, compute: Callable[[], np.ndarray]) -> np.ndarray:
    """Given values where present (not NaN), else the computed ones."""
    missing = np.isnan(given)
    if not missing.any():
        return given
    derived = compute()
    return derived if missing.all() else np.where(missing, derived, given)


def local_fit(t: np.ndarray, y: np.ndarray, samples: int, order: int
              ) -> tuple[np.ndarray, np.ndarray]:
    """First and second time derivatives of y (N, k) by local polynomial fits.

    Each sample's window is the `samples` samples centred on it, shifted inwards at the
    ends of the arrays. Windows of uniform steps use Savitzky–Golay weights scaled by
    their mean step; others a least-squares fit of their own. A window whose values are
    all equal gives derivatives of exactly 0.

    Raises:
        ValueError: fewer samples than the window, or a window not larger than order.
    """
    n = len(t)
    if samples % 2 == 0 or samples <= order:
        raise ValueError(f"the window must be odd and longer than the order {order}: "
                         f"{samples}")
    if n < samples:
        raise ValueError(f"{n} samples are fewer than the window ({samples})")
    half = samples // 2
    starts = np.clip(np.arange(n) - half, 0, n - samples)
    out = np.empty((2, *y.shape))
    centred = np.arange(half, n - half)
    uniform = centred[_uniform_windows(t, samples)]
    if uniform.size:
        out[:, uniform] = _filter(t, y, uniform, samples, order)
    rest = np.setdiff1d(np.arange(n), uniform, assume_unique=True)
    if rest.size:
        out[:, rest] = _uneven(t, y, rest, starts, samples, order)
    return out[0], out[1]


def _uneven(t: np.ndarray, y: np.ndarray, centres: np.ndarray, starts: np.ndarray,
            samples: int, order: int) -> np.ndarray:
    """Least-squares derivatives (2, c, k) at `centres` (ascending) of windows starting
    at `starts` (N,), from sums shared by neighbouring windows (`block_fits`); where
    those give no finite value (an overflow, or a non-finite value at a block's
    reference sample), from the window's own weights (`_direct_fits`)."""
    fitted = block_fits(t, y, centres, starts, samples, order)
    bad = ~np.isfinite(fitted).all(axis=(0, 2))
    if bad.any():
        fitted[:, bad] = _direct_fits(t, y, centres[bad], starts, samples, order)
    # a still window (a held joint's encoder repeats its value): exactly at rest, where
    # the fit gives 0 only to rounding and sign(q̇) of 1e-12 would be Coulomb's ±c
    changes = _still(y)
    fitted[:, changes[starts[centres] + samples - 1] == changes[starts[centres]]] = 0.0
    return fitted


def _direct_fits(t: np.ndarray, y: np.ndarray, centres: np.ndarray, starts: np.ndarray,
                 samples: int, order: int) -> np.ndarray:
    """Least-squares derivatives (2, c, k) at `centres`, each window's weights computed
    and applied on its own (`_weights`): O(c·samples·order)."""
    out = np.empty((2, len(centres), y.shape[1]))
    batch = max(1, _BATCH // samples)
    for low in range(0, centres.size, batch):
        index = centres[low:low + batch]
        columns = starts[index, None] + np.arange(samples)
        weights = _weights(t[columns] - t[index, None], order)  # (c, 2, w)
        out[:, low:low + batch] = np.moveaxis(weights @ y[columns], 1, 0)
    return out


def _still(y: np.ndarray) -> np.ndarray:
    """(N, k): how many of the steps up to each sample change the value; the samples
    a..b are all equal exactly when the count at b is the count at a (O(N), where
    comparing each window's values would be O(N·w))."""
    changes = np.zeros(y.shape, dtype=np.int64)
    np.cumsum(np.diff(y, axis=0) != 0, axis=0, out=changes[1:])
    return changes


def _uniform_windows(t: np.ndarray, samples: int) -> np.ndarray:
    """For each centred window (samples half .. n − half − 1): are its steps uniform?"""
    steps = np.diff(t)
    views = np.lib.stride_tricks.sliding_window_view(steps, samples - 1)
    mean = views.mean(axis=1)
    return np.asarray((views.max(axis=1) - views.min(axis=1)) <= UNIFORM_RTOL * mean)


def _filter(t: np.ndarray, y: np.ndarray, centres: np.ndarray, samples: int,
            order: int) -> np.ndarray:
    """Savitzky–Golay derivatives at centred windows of uniform steps: (2, c, k)."""
    half = samples // 2
    unit = _weights((np.arange(samples) - half)[None, :].astype(float), order)[0]  # (2, w)
    h = (t[centres + half] - t[centres - half]) / (samples - 1)
    views = np.lib.stride_tricks.sliding_window_view(y, samples, axis=0)  # (n-w+1, k, w)
    first = (views @ unit[0])[centres - half] / h[:, None]
    second = (views @ unit[1])[centres - half] / (h**2)[:, None]
    # the weights sum to 0 only to rounding: a still window is set exactly at rest (a
    # held joint's encoder repeats its value, and sign(q̇) of 1e-12 is Coulomb's ±c)
    changes = _still(y)
    still = changes[centres + half] == changes[centres - half]
    first[still] = 0.0
    second[still] = 0.0
    return np.stack([first, second])


def _weights(offsets: np.ndarray, order: int) -> np.ndarray:
    """Weights (c, 2, w) giving the 1st and 2nd derivatives at offset 0 of the degree-
    `order` least-squares polynomial through samples at `offsets` (c, w), ascending
    along w (the samples' times less the centre's)."""
    # the times ascend, so the farthest sample from the centre is the first or the last
    scale = np.maximum(np.abs(offsets[..., :1]), np.abs(offsets[..., -1:]))
    x = offsets / scale  # powers of O(1): well-conditioned normal equations
    powers = np.empty((2 * order + 1, *x.shape))  # x^p, p = 0 … 2·order
    powers[0] = 1.0
    for p in range(1, 2 * order + 1):
        np.multiply(powers[p - 1], x, out=powers[p])
    moments = powers.sum(axis=-1).T  # (c, 2p + 1): the Hankel entries of VᵀV
    index = np.arange(order + 1)
    gram = moments[:, index[:, None] + index[None, :]]  # (c, p + 1, p + 1)
    unit = np.zeros((order + 1, 2))
    unit[1, 0] = unit[2, 1] = 1.0
    rows = np.linalg.solve(gram, np.broadcast_to(unit, (len(gram), order + 1, 2)))
    weights = np.einsum("pcw,cpd->cdw", powers[:order + 1], rows)
    weights[:, 0, :] /= scale
    weights[:, 1, :] *= math.factorial(2) / scale**2
    return weights
