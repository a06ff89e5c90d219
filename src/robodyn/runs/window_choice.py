"""The derivation of a run's q̈ chosen from its own samples: numpy.gradient where the
data are noise-free, else the Savitzky–Golay window with the least estimated error.

The rule (docs/architecture.md, "Derivatives say how"), on the first `PROBE_ROWS` rows
only, so that a streamed file needs bounded memory and every chunking gets the choice
(and hence the values) of the whole file:

1. Noise. Per column (q, or a recorded q̇ where q̈ comes from it): every sample is
   predicted by the cubic through its two neighbours either side, at their recorded
   times. For white noise of variance σ² the normalised prediction errors e have
   lag-1 correlation −0.8 (uniform steps), while the part of e that comes from the
   signal's curvature varies slowly (correlation ≈ +1) and cancels in
   σ² = (mean e² − mean eᵢeᵢ₊₁) / 1.8. So planned motion sampled coarsely is not taken
   for noise, and quantised or encoder noise is.
2. Noise-free. If σ adds less than `NOISE_FREE` of the RMS of q̈ to numpy.gradient's
   q̈ on every column (σ·√0.375/h² from q, σ·√0.5/h from q̇), the data are noise-free:
   numpy.gradient keeps them exact (nothing is smoothed), unless its truncation error
   (its q̈ against an order-6 fit over 9 samples) exceeds `ACCURACY` of q̈'s RMS, as for
   fast motion sampled at 100 Hz: then step 3 picks a fit (the shortest, as a rule).
3. Window. Otherwise, for odd windows of 7 samples up to `MAX_WINDOW` (×≈1.25), the
   error of the order-4 fit's q̈ is estimated at up to `CENTRES` interior samples as
   bias² + variance: the variance σ²·Σw² from the fit's own weights (uneven steps
   included), the bias² from the order-4 fit's difference to an order-6 fit over the
   same samples (whose bias is of higher order), less that difference's noise
   σ²·Σ(w₄ − w₆)². The window minimises the sum over columns of each column's error
   relative to its own least (errors below `ACCURACY` of the column's q̈ count as that
   floor), so one window serves every joint.
"""

from __future__ import annotations

import math
from dataclasses import replace

import numpy as np

from robodyn.runs.derivatives import DEFAULT_ORDER, DEFAULT_WINDOW, Derivation, _weights, gradient

MAX_MAGNITUDE = 1e100  # [SI] beyond any joint value, rate or torque; its square is finite
# (`dynamics.run_guard` refuses such values with their row; this module only declines them)
PROBE_ROWS = 8192  # the rows the choice looks at: bounded memory, chunk-independent
MIN_ROWS = 64  # fewer rows cannot tell noise from motion: the source's default is kept
CENTRES = 400  # samples at which each window's error is estimated
MAX_WINDOW = 1.0  # [s]: the longest window considered
GROWTH = 1.25  # the ratio of successive windows
NOISE_FREE = 1e-3  # noise adding less than this share of q̈'s RMS to numpy.gradient's
ACCURACY = 1e-3  # errors below this share of a column's q̈ RMS are as good as none
_RHO = -0.8  # lag-1 correlation of the cubic predictions' errors for white noise
REFERENCE_ORDER = 6


def resolve(how: Derivation, t: np.ndarray, q: np.ndarray, qd: np.ndarray | None,
            kind: str, angular: np.ndarray | None = None) -> Derivation:
    """`how` ready to use on a run whose first rows are t, q, q̇ (NaN where not
    recorded, or None): "auto" chosen from them (`choose`; a run too short to judge gets
    its kind's default: numpy.gradient for a "table", else `DEFAULT_WINDOW`), a
    Savitzky–Golay window with its sample count fixed."""
    if how.method != "auto":
        return how.fixed(t)
    chosen = choose(t, q, qd, angular)
    if chosen is not None:
        return chosen
    if not _judgeable(q, qd):
        return Derivation("gradient", choice="values beyond any joint's (refused below)")
    why = (f"the default for {'tables' if kind == 'table' else 'recorded runs'}: "
           f"{len(t)} samples are too few to tell noise from motion")
    if kind == "table":
        return Derivation("gradient", choice=why)
    default = Derivation("savgol", DEFAULT_WINDOW).fixed(t)
    if default.samples <= len(t):
        return replace(default, choice=why)
    return _short_run(t, default.samples)


def _short_run(t: np.ndarray, wanted: int) -> Derivation:
    """A recorded run shorter than the default window: the longest odd window of at
    most half its samples, or numpy.gradient when that is under DEFAULT_ORDER + 3."""
    samples = (len(t) // 2 - 1) | 1
    why = (f"{len(t)} samples are too few to tell noise from motion, and fewer than the "
           f"{wanted} of the default {DEFAULT_WINDOW * 1e3:g} ms window")
    if samples < DEFAULT_ORDER + 3:
        return Derivation("gradient", choice=f"{why}: numpy.gradient")
    h = float(np.median(np.diff(t)))
    return Derivation("savgol", samples * h, DEFAULT_ORDER, samples,
                      choice=f"{why}: a window of {samples} samples (at most half the run)")


def _judgeable(q: np.ndarray, qd: np.ndarray | None) -> bool:
    """Whether the first rows' values are finite and within MAX_MAGNITUDE (else their
    squares overflow; `dynamics.run_guard` refuses them with their row)."""
    rows = np.asarray(q[:PROBE_ROWS], dtype=float)
    if not np.all(np.abs(rows) <= MAX_MAGNITUDE):
        return False
    if qd is None:
        return True
    rates = np.asarray(qd[:PROBE_ROWS], dtype=float)
    return bool(np.all(np.isnan(rates) | (np.abs(rates) <= MAX_MAGNITUDE)))


def choose(t: np.ndarray, q: np.ndarray, qd: np.ndarray | None,
           angular: np.ndarray | None = None) -> Derivation | None:
    """The derivation the first rows of a run call for, or None for too few rows (or
    values no joint has, which the run's checks refuse).

    Args:
        t: times [s] (N,), increasing.
        q: positions (N, n); qd: velocities (N, n), NaN where not recorded, or None.
        angular: per joint, whether its unit is rad (else m), for the words.
    """
    t = np.asarray(t[:PROBE_ROWS], dtype=float)
    if len(t) < MIN_ROWS or not _judgeable(q, qd):
        return None
    q = np.asarray(q[:PROBE_ROWS], dtype=float)
    recorded = (np.zeros(q.shape[1], dtype=bool) if qd is None
                else ~np.isnan(qd[:PROBE_ROWS]).any(axis=0))
    y = q.copy()
    if recorded.any():
        y[:, recorded] = np.asarray(qd[:PROBE_ROWS], dtype=float)[:, recorded]  # type: ignore[index]
    order = np.where(recorded, 1, 2)  # the derivative of y that q̈ is
    moving = np.ptp(y, axis=0) > 0
    sigma = noise(t, y)
    h = float(np.median(np.diff(t)))
    rate = _gradient_rate(t, y, order)
    scale = np.sqrt(np.mean(rate**2, axis=0))
    gain = np.where(order == 2, math.sqrt(0.375) / h**2, math.sqrt(0.5) / h)
    steps = _steps_words(t)
    words = _noise_words(sigma, recorded, angular)
    if not np.any(moving & (sigma * gain > NOISE_FREE * scale)):
        coarse = _gradient_bias(t, y, order, rate)
        if not np.any(moving & (coarse > ACCURACY * scale)):
            return Derivation("gradient", choice=f"the data are noise-free ({words}){steps}")
        samples, error = _best_window(t, y, order, sigma, scale, moving)
        return Derivation("savgol", samples * h, DEFAULT_ORDER, samples,
                          choice=f"the data are noise-free ({words}) but too coarse for "
                                 f"numpy.gradient (its q̈ off by {coarse[moving].max():.2g}"
                                 f" RMS): the fit of least estimated q̈ error ({error:.2g})"
                                 f"{steps}")
    samples, error = _best_window(t, y, order, sigma, scale, moving)
    return Derivation("savgol", samples * h, DEFAULT_ORDER, samples,
                      choice=f"chosen from the data ({words}; estimated q̈ error "
                             f"{error:.2g} RMS at most){steps}")


def noise(t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The white noise's standard deviation in each column of y (N, k), in y's units:
    step 1 of the module's rule (N ≥ 6)."""
    centre = np.arange(2, len(t) - 2)
    around = centre[:, None] + np.array([-2, -1, 1, 2])
    x = t[around] - t[centre, None]  # (c, 4) offsets of the neighbours
    weights = np.ones_like(x)  # Lagrange weights of the cubic through them, at 0
    for a in range(4):
        for b in range(4):
            if a != b:
                weights[:, a] *= -x[:, b] / (x[:, a] - x[:, b])
    error = y[centre] - np.einsum("cj,cjk->ck", weights, y[around])
    error /= np.sqrt(1 + (weights**2).sum(axis=1))[:, None]
    variance = (np.mean(error**2, axis=0)
                - np.mean(error[1:] * error[:-1], axis=0)) / (1 - _RHO)
    return np.sqrt(np.maximum(variance, 0.0))


def _gradient_rate(t: np.ndarray, y: np.ndarray, order: np.ndarray) -> np.ndarray:
    """q̈ by numpy.gradient's formulas, per column."""
    first = gradient(y, t)
    return np.where(order == 2, gradient(first, t), first)


def _gradient_bias(t: np.ndarray, y: np.ndarray, order: np.ndarray,
                   rate: np.ndarray) -> np.ndarray:
    """The RMS of numpy.gradient's q̈ less an order-6 fit's over 9 samples, per column:
    on noise-free data, gradient's truncation error (the fit's is of higher order)."""
    centres = np.unique(np.linspace(4, len(t) - 5, CENTRES).astype(int))
    columns = centres[:, None] + np.arange(-4, 5)
    weights = _weights(t[columns] - t[centres, None], REFERENCE_ORDER)  # (c, 2, 9)
    out = np.empty(y.shape[1])
    for derivative in (1, 2):
        which = order == derivative
        if which.any():
            fit = np.einsum("cw,cwk->ck", weights[:, derivative - 1], y[columns][:, :, which])
            out[which] = np.sqrt(np.mean((rate[centres][:, which] - fit) ** 2, axis=0))
    return out


def _best_window(t: np.ndarray, y: np.ndarray, order: np.ndarray, sigma: np.ndarray,
                 scale: np.ndarray, moving: np.ndarray) -> tuple[int, float]:
    """The window (samples) with the least estimated q̈ error, and that error's RMS
    (largest over columns): step 3 of the module's rule."""
    h = float(np.median(np.diff(t)))
    longest = min(len(t) // 4, int(MAX_WINDOW / h))
    candidates = [DEFAULT_ORDER + 3]
    while (nxt := int(candidates[-1] * GROWTH) | 1) <= longest:
        candidates.append(nxt if nxt > candidates[-1] else candidates[-1] + 2)
    errors = np.array([_window_error(t, y, order, sigma, m) for m in candidates])
    floor = (ACCURACY * scale) ** 2
    best = np.maximum(errors.min(axis=0), floor)
    relative = np.where(moving & (best > 0), errors / np.where(best > 0, best, 1.0), 0.0)
    pick = int(np.argmin(relative.sum(axis=1)))
    return candidates[pick], float(np.sqrt(errors[pick][moving].max()))


def _window_error(t: np.ndarray, y: np.ndarray, order: np.ndarray, sigma: np.ndarray,
                  samples: int) -> np.ndarray:
    """The estimated mean-square q̈ error of an order-4 fit over `samples`, per column."""
    half = samples // 2
    centres = np.unique(np.linspace(half, len(t) - half - 1, CENTRES).astype(int))
    columns = centres[:, None] + np.arange(-half, half + 1)
    offsets = t[columns] - t[centres, None]
    fit = _weights(offsets, DEFAULT_ORDER)  # (c, 2, w)
    reference = _weights(offsets, REFERENCE_ORDER)
    values = y[columns]  # (c, w, k)
    out = np.empty(y.shape[1])
    for derivative in (1, 2):
        which = order == derivative
        if not which.any():
            continue
        w4, w6 = fit[:, derivative - 1], reference[:, derivative - 1]  # (c, w)
        difference = np.einsum("cw,cwk->ck", w4 - w6, values[:, :, which])
        variance = np.mean((w4**2).sum(axis=1))
        spread = np.mean(((w4 - w6) ** 2).sum(axis=1))
        bias = np.maximum(np.mean(difference**2, axis=0) - sigma[which]**2 * spread, 0.0)
        out[which] = bias + sigma[which]**2 * variance
    return out


def _noise_words(sigma: np.ndarray, recorded: np.ndarray,
                 angular: np.ndarray | None) -> str:
    """"noise of q up to 1e-04 rad, of q̇ up to 2e-03 rad/s" (the largest per kind)."""
    said = []
    for flag, name, unit in ((False, "q", ""), (True, "q̇", "/s")):
        which = recorded == flag
        if which.any():
            rad = angular is None or bool(np.all(angular[which]))
            said.append(f"noise of {name} {sigma[which].max():.2g} "
                        f"{'rad' if rad else 'SI'}{unit}")
    return ", ".join(said)


def _steps_words(t: np.ndarray) -> str:
    """Where steps vary by more than 10 %: their range, and how they are fitted."""
    steps = np.diff(t)
    low, high, mid = steps.min(), steps.max(), np.median(steps)
    if high - low <= 0.1 * mid:
        return ""
    return (f"; uneven steps ({low * 1e3:.2g}–{high * 1e3:.2g} ms, median "
            f"{mid * 1e3:.2g} ms): each sample fitted at its recorded times, no resampling")
