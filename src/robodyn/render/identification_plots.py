"""identify's report plots: measured against predicted torque, residual spectra and the
parameter changes, drawn with `render.plots` (the module that imports matplotlib, as
deterministic SVG).

Torques are drawn at most `POINTS` samples per line (every k-th sample); spectra are the
amplitude spectrum of the residual τ_meas − τ_model on a uniform grid (the samples
interpolated linearly onto their median step, as the fit's resampling does), at most
`BINS` frequency bins (each bin's largest amplitude, so peaks survive).
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from robodyn.identification.result import Identification, Trace
from robodyn.render.plots import (
    BLUE,
    GREY,
    ORANGE,
    PANEL,
    figure,
    log_y,
    panels,
    plain,
    small_multiples,
    svg_text,
)

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from robodyn.identification.uncertainty import Spread

POINTS = 1000  # samples drawn per line, at most
BINS = 400  # frequency bins of a spectrum, at most
BEFORE_LABEL = "URDF (before)"
AFTER_LABEL = "identified (after)"


def _size(count: int) -> tuple[float, float]:
    rows, columns = panels(count)
    return PANEL[0] * columns + 0.2, PANEL[1] * rows + 0.5


def stride(total: int) -> int:
    """Every how many samples a torque line is drawn."""
    return max(1, -(-total // POINTS))


def torque_plot(trace: Trace, joints: Sequence[str], prismatic: Sequence[bool]) -> str:
    """τ_meas, the URDF's τ and the identified τ per joint over time [s]."""
    k = stride(len(trace.t))
    t = trace.t[::k]
    with figure(*_size(len(joints))) as fig:
        axes = small_multiples(fig, len(joints))
        for j, (ax, name) in enumerate(zip(axes, joints, strict=True)):
            measured = trace.measured[::k, j]
            if np.isfinite(measured).any():
                ax.plot(t, measured, color=GREY, linewidth=0.8, label="measured")
            ax.plot(t, trace.before[::k, j], color=ORANGE, linewidth=0.8, label=BEFORE_LABEL)
            ax.plot(t, trace.after[::k, j], color=BLUE, linewidth=0.8, label=AFTER_LABEL)
            title = plain(name) + ("" if np.isfinite(measured).any() else " (not measured)")
            ax.set_title(title, loc="left")
            ax.set_xlabel("t [s]")
            ax.set_ylabel("force [N]" if prismatic[j] else "torque [N·m]")
        _legend(fig, axes)
        return svg_text(fig)


def amplitude_spectrum(t: np.ndarray, residual: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Frequencies [Hz] and the one-sided amplitude spectrum of a residual (N,) sampled
    at times t, on the uniform grid of the median step (linear interpolation).

    A sine of amplitude A at a bin's frequency has amplitude A; the constant part (an
    offset) is the 0 Hz value.
    """
    if len(t) < 4:
        return np.zeros(0), np.zeros(0)
    step = float(np.median(np.diff(t)))
    if not step > 0:
        return np.zeros(0), np.zeros(0)
    # the span in steps, rounding's shortfall forgiven: 1.99 / 0.01 is 198.99999999999997,
    # and truncating it dropped a uniform run's last sample (bins of N − 1 samples)
    grid = t[0] + step * np.arange(int((t[-1] - t[0]) / step + 1e-9) + 1)
    uniform = np.interp(grid, t, residual)
    amplitude = np.abs(np.fft.rfft(uniform)) / len(uniform)
    amplitude[1:] *= 2.0
    if len(uniform) % 2 == 0:
        amplitude[-1] /= 2.0  # the Nyquist bin has no mirror
    return np.fft.rfftfreq(len(uniform), step), amplitude


def binned(frequency: np.ndarray, amplitude: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """At most `BINS` points: each bin's first frequency and its largest amplitude."""
    if len(frequency) <= BINS:
        return frequency, amplitude
    edges = np.linspace(0, len(frequency), BINS + 1).astype(int)
    return frequency[edges[:-1]], np.maximum.reduceat(amplitude, edges[:-1])


def spectrum_plot(trace: Trace, joints: Sequence[str], prismatic: Sequence[bool]) -> str:
    """The residual's amplitude spectrum per joint, before and after, log amplitude."""
    with figure(*_size(len(joints))) as fig:
        axes = small_multiples(fig, len(joints))
        for j, (ax, name) in enumerate(zip(axes, joints, strict=True)):
            measured = trace.measured[:, j]
            if not np.isfinite(measured).all():
                ax.set_title(plain(name) + " (not measured)", loc="left")
                continue
            for model, color, label in ((trace.before, ORANGE, BEFORE_LABEL),
                                        (trace.after, BLUE, AFTER_LABEL)):
                f, a = binned(*amplitude_spectrum(trace.t, measured - model[:, j]))
                ax.plot(f, np.maximum(a, 1e-12), color=color, linewidth=0.8, label=label)
            log_y(ax)
            ax.set_title(plain(name), loc="left")
            ax.set_xlabel("frequency [Hz]")
            ax.set_ylabel("amplitude [N]" if prismatic[j] else "amplitude [N·m]")
        _legend(fig, axes)
        return svg_text(fig)


def links_plot(found: Identification) -> str:
    """Per link, URDF → identified mass, centre of mass and principal moments with ±1σ
    bars (hollow markers: kept from the prior)."""
    names = [v.name for v in found.links]
    with figure(PANEL[0] * 3 + 0.2, PANEL[1] + 1.2) as fig:
        axes = small_multiples(fig, 3)
        x = np.arange(len(names), dtype=float)
        _changes(axes[0], x, [[v.mass[0]] for v in found.links],
                 [[v.mass[1]] for v in found.links],
                 [v.spread.mass if v.spread else None for v in found.links], 1.0)
        _changes(axes[1], x, [v.com[0] for v in found.links], [v.com[1] for v in found.links],
                 [v.spread.com if v.spread else None for v in found.links], 1000.0)
        _changes(axes[2], x, [v.principal[0] for v in found.links],
                 [v.principal[1] for v in found.links],
                 [v.spread.principal if v.spread else None for v in found.links], 1.0)
        for ax, title, unit in zip(axes, ("mass", "centre of mass (x, y, z)",
                                          "principal moments (ascending)"),
                                   ("[kg]", "[mm]", "[kg·m²]"), strict=True):
            ax.set_title(title, loc="left")
            ax.set_ylabel(unit)
            ax.set_xticks(x, [plain(n) for n in names], rotation=60, ha="right")
        _legend(fig, axes)
        return svg_text(fig)


def joints_plot(found: Identification) -> str:
    """Per joint, URDF → identified viscous and Coulomb friction, armature and offset
    with ±1σ bars."""
    values = found.joint_values
    names = [v.name for v in values]
    kinds = ("viscous", "coulomb", "armature", "offset")
    titles = ("viscous friction b", "Coulomb friction c", "armature", "offset")
    with figure(PANEL[0] * 2 + 0.2, 2 * PANEL[1] + 1.6) as fig:
        axes = small_multiples(fig, 4)
        x = np.arange(len(names), dtype=float)
        for ax, kind, title in zip(axes, kinds, titles, strict=True):
            pairs = [getattr(v, kind) for v in values]
            spreads = [getattr(v.spread, kind) if v.spread else None for v in values]
            _changes(ax, x, [[p[0]] for p in pairs], [[p[1]] for p in pairs], spreads, 1.0)
            ax.set_title(title + " (SI)", loc="left")
            ax.set_xticks(x, [plain(n) for n in names], rotation=60, ha="right")
        _legend(fig, axes)
        return svg_text(fig)


def _changes(ax: Axes, x: np.ndarray, old: Sequence[Sequence[float]],
             new: Sequence[Sequence[float]], spreads: Sequence[Spread | None],
             factor: float) -> None:
    """Old values (orange) and new ones with ±1σ bars (blue; hollow where the runs do
    not determine them), side by side per position x; components spread around it."""
    width = 0.8 / max(len(old[0]) if old else 1, 1)
    for c in range(len(old[0]) if old else 0):
        offset = (c - (len(old[0]) - 1) / 2) * width
        before = np.array([o[c] for o in old]) * factor
        after = np.array([n[c] for n in new]) * factor
        error = np.array([s.error[c] if s else 0.0 for s in spreads]) * factor
        known = np.array([bool(s.determined[c]) if s else False for s in spreads])
        ax.plot(x + offset - 0.1 * width, before, "s", color=ORANGE, markersize=3,
                label="URDF")
        for mask, face, label in ((known, BLUE, "identified ± 1σ"),
                                  (~known, "white", "identified, kept from the prior")):
            if mask.any():
                ax.errorbar(x[mask] + offset + 0.1 * width, after[mask], yerr=error[mask],
                            fmt="o", color=BLUE, markerfacecolor=face, markersize=3,
                            elinewidth=0.8, capsize=1.5, label=label)


def _legend(fig: Figure, axes: list[Axes]) -> None:
    """One legend for all panels, above them (each label once)."""
    seen: dict[str, Artist] = {}
    for ax in axes:
        for handle, text in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(text, handle)
    if seen:
        fig.legend(list(seen.values()), list(seen), loc="outside upper center",
                   ncols=min(len(seen), 4), frameon=False)
