"""Plots for reports: matplotlib figures written as deterministic SVG text.

The only module that imports matplotlib, and only when a plot is drawn. Figures are
made with matplotlib's object-oriented API (`matplotlib.figure.Figure`, no pyplot, no
GUI backend), so nothing global changes and nothing is shown. The same data always
give the same bytes: fixed `svg.hashsalt` (element ids), no date or creator metadata,
glyphs drawn as paths from the DejaVu Sans font matplotlib ships (a page looks the same
on every machine and needs no font). Text from a URDF is never read as mathtext, and log
axes are labelled in plain text (10⁻⁴ with Unicode superscripts, as DejaVu Sans draws
them): matplotlib's own log labels are mathtext, and parsing them is a third of the time
a report's check figures take to draw.
"""

from __future__ import annotations

import contextlib
import io
import math
import re
import warnings
from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from robodyn.errors import inline

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

BLUE, ORANGE, RED, GREY, GREEN = "#1f5fa8", "#d9730d", "#b00020", "#6b6b6b", "#176b2c"
WIDTH = 7.0  # [in] of a full-width figure
PANEL = (2.3, 1.75)  # [in] of one small multiple
COLUMNS = 3
MINOR_DECADES = 3.0  # a log axis spanning more decades has no minor ticks
_METADATA = re.compile(r"\s*<metadata>.*?</metadata>", re.S)
_MATHDEFAULT = re.compile(r"\$\\mathdefault\{(.*)\}\$")
_EXPONENT = re.compile(r"\^\{(-?\d+)\}")
_SUPERSCRIPT = str.maketrans("-0123456789", "⁻⁰¹²³⁴⁵⁶⁷⁸⁹")
_STYLE: dict[str, Any] = {
    "svg.hashsalt": "robodyn",
    "svg.fonttype": "path",
    "font.family": "DejaVu Sans",
    "font.size": 8.0,
    "axes.titlesize": 8.0,
    "axes.labelsize": 8.0,
    "legend.fontsize": 7.0,
    "xtick.labelsize": 7.0,
    "ytick.labelsize": 7.0,
    "axes.grid": True,
    "grid.color": "#dddddd",
    "grid.linewidth": 0.5,
    "axes.spines.top": False,
    "axes.spines.right": False,
    "lines.linewidth": 1.2,
    "figure.dpi": 72.0,
    # Titles sit at the top of their axes (where matplotlib's automatic placement puts
    # them unless something is drawn above the axes: see `svg_text`), so the layout does
    # not measure every y axis again for each title.
    "axes.titley": 1.0,
}


def plain(text: str) -> str:
    """Text for a label that matplotlib must not read as mathtext ($ escaped), on one
    line (a name's newlines and controls escaped, `errors.inline`)."""
    return inline(text).replace("$", r"\$")


@contextlib.contextmanager
def figure(width: float, height: float) -> Iterator[Figure]:
    """A matplotlib Figure of `width` × `height` [in], drawn with the report's style."""
    import matplotlib
    from matplotlib.backends.backend_svg import FigureCanvasSVG
    from matplotlib.figure import Figure

    with matplotlib.rc_context(_STYLE), warnings.catch_warnings():  # type: ignore[arg-type]
        warnings.simplefilter("ignore")  # missing glyphs of exotic names: boxes are drawn
        made = Figure(figsize=(width, height), layout="constrained")
        FigureCanvasSVG(made)  # the layout measures text as the SVG renderer draws it
        yield made


def plain_log_label(label: str) -> str:
    """A label of matplotlib's log formatter (`$\\mathdefault{2\\times10^{-3}}$`) as
    plain text (`2×10⁻³`); other labels unchanged."""
    body = _MATHDEFAULT.fullmatch(label)
    if body is None:
        return label
    text = body.group(1).replace(r"\times", "×")
    return _EXPONENT.sub(lambda m: m.group(1).translate(_SUPERSCRIPT), text)


def log_y(ax: Axes) -> None:
    """A log-scale y axis labelled in plain text (see the module): matplotlib's log
    locators and its scientific-notation labels, written without mathtext; minor ticks
    (2–9 × 10ᵏ) only where the axis spans at most `MINOR_DECADES` decades, where they
    carry labels or help read a value. Over more, they are unlabelled marks, 8 a decade,
    and drawing them was 40% of a 6-panel residual spectrum's time."""
    from matplotlib.ticker import LogFormatterSciNotation, LogLocator

    class PlainLogFormatter(LogFormatterSciNotation):
        """`LogFormatterSciNotation`'s labels as plain text."""

        def __call__(self, x: float, pos: int | None = None) -> str:
            return plain_log_label(super().__call__(x, pos))

    class FewDecadesMinorLocator(LogLocator):
        """matplotlib's minor log locator, with no ticks on an axis spanning more than
        `MINOR_DECADES` decades."""

        def __call__(self) -> Sequence[float]:
            low, high = sorted(self.axis.get_view_interval()) if self.axis else (0, 0)
            if low > 0 and math.log10(high / low) > MINOR_DECADES:
                return []
            return super().__call__()

    ax.set_yscale("log")
    ax.yaxis.set_major_formatter(PlainLogFormatter(10.0))
    ax.yaxis.set_minor_formatter(PlainLogFormatter(10.0, labelOnlyBase=False))
    ax.yaxis.set_minor_locator(FewDecadesMinorLocator(10.0, subs="auto"))


def svg_text(fig: Figure) -> str:
    """The figure as an SVG document: no metadata (no date, no creator, no version), ids
    from a fixed salt.

    Call it inside `figure(...)`, so that the style applies to the saving too. The
    constrained layout runs once, here, with the SVG renderer; the figure is then saved
    without a layout engine, which spares `savefig` a whole dry-run draw of the figure
    before the real one (the bytes are the same: the layout is the same). Titles are
    placed at the top of their axes (`axes.titley`), as matplotlib's automatic placement
    places them unless an axis draws above its axes (a y multiplier such as "1e-6", top
    tick labels); a figure with one gets the automatic placement.
    """
    engine = fig.get_layout_engine()
    if engine is not None:
        automatic = _automatic_titles(fig, any(_above(ax) for ax in fig.axes))
        engine.execute(fig)
        # a multiplier that only the laid-out size of an axis shows: lay out again
        if not automatic and _automatic_titles(fig, any(_above(ax) for ax in fig.axes)):
            engine.execute(fig)
        fig.set_layout_engine(None)
    buffer = io.StringIO()
    fig.savefig(buffer, format="svg", metadata={"Date": None, "Creator": None})
    return _METADATA.sub("", buffer.getvalue(), count=1)


def _above(ax: Axes) -> bool:
    """Whether an axis draws text above the axes, where a title sits: a y offset or
    multiplier (from the ticks at the axes' present size), or x tick labels or a label
    at the top."""
    formatter = ax.yaxis.get_major_formatter()
    # the formatter's offset, as updating the ticks sets it (`Axis._update_ticks` formats
    # the locator's locations), without laying out a label per tick: that is done once,
    # by the layout, instead of once more here
    formatter.format_ticks(list(ax.yaxis.get_majorticklocs()))
    offset = ax.yaxis.get_visible() and ax.yaxis.offsetText.get_visible() and \
        formatter.get_offset()
    return bool(offset) or ax.xaxis.get_ticks_position() in ("top", "unknown") or \
        ax.xaxis.get_label_position() == "top"


def _automatic_titles(fig: Figure, automatic: bool) -> bool:
    """Give the figure's titles matplotlib's automatic placement (lifted over what an
    axis draws above its axes) when `automatic`; returns `automatic`."""
    if automatic:
        for ax in fig.axes:
            # what `axes.titley: None` would have set (private: matplotlib has no API)
            ax._autotitlepos = True  # type: ignore[attr-defined]
    return automatic


def panels(count: int) -> tuple[int, int]:
    """Rows and columns of small multiples for `count` panels."""
    columns = min(COLUMNS, max(count, 1))
    return math.ceil(count / columns), columns


def small_multiples(fig: Figure, count: int) -> list[Axes]:
    """`count` axes in a grid (the unused cells of the last row left empty)."""
    rows, columns = panels(count)
    grid = fig.add_gridspec(rows, columns)
    return [fig.add_subplot(grid[i // columns, i % columns]) for i in range(count)]


def limit_lines(ax: Axes, limit: float, label: str | None = "limit") -> None:
    """±limit as dashed red lines (nothing for NaN: no limit)."""
    if not np.isfinite(limit):
        return
    ax.axhline(limit, color=RED, linestyle="--", linewidth=0.9, label=label)
    ax.axhline(-limit, color=RED, linestyle="--", linewidth=0.9)


def keep_visible(ax: Axes, values: list[np.ndarray], limit: float) -> None:
    """Y limits that show the limit lines and the data, and never zoom into rounding
    noise (a span below 1e-9 of the largest value shown is widened)."""
    finite = [v[np.isfinite(v)] for v in values]
    data = np.concatenate([v.ravel() for v in finite]) if finite else np.zeros(1)
    top = max(float(np.abs(data).max(initial=0.0)), limit if np.isfinite(limit) else 0.0)
    top = top if top > 0 else 1.0
    ax.set_ylim(-1.12 * top, 1.12 * top)


def band(ax: Axes, x: np.ndarray, low: np.ndarray, high: np.ndarray, color: str,
         label: str) -> None:
    """A min–max band with its edges drawn (a line where min = max)."""
    ax.fill_between(x, low, high, color=color, alpha=0.25, linewidth=0, label=label)
    ax.plot(x, high, color=color, linewidth=0.9)
    ax.plot(x, low, color=color, linewidth=0.9)


def energy_plot(time: np.ndarray, kinetic: np.ndarray, potential: np.ndarray,
                drift_limit: float, peak_kinetic: float) -> str:
    """Energies [J] of the drift simulation over time [s], and the relative drift.

    Args:
        time: [s]; kinetic, potential: [J] at those times.
        drift_limit: the tolerance of the relative drift.
        peak_kinetic: the largest kinetic energy [J], the drift's scale.
    """
    total = kinetic + potential
    scale = peak_kinetic if peak_kinetic > 1e-12 else 1.0
    drift = np.maximum(np.abs(total - total[0]) / scale, 1e-16)
    with figure(WIDTH, 2.6) as fig:
        left, right = fig.subplots(1, 2)
        left.plot(time, total, color="black", label="total")
        left.plot(time, kinetic, color=BLUE, label="kinetic")
        left.plot(time, potential, color=ORANGE, label="potential")
        left.set(xlabel="t [s]", ylabel="energy [J]", title="energy of the unforced run")
        left.legend(loc="best")
        log_y(right)
        right.plot(time, drift, color="black", label="|E(t) − E(0)| / max kinetic")
        right.axhline(drift_limit, color=RED, linestyle="--", linewidth=0.9,
                      label=f"tolerance {drift_limit:g}")
        right.set_ylim(1e-16, max(10 * drift_limit, 10 * float(drift.max())))
        right.set(xlabel="t [s]", ylabel="relative drift", title="energy drift")
        right.legend(loc="lower right")
        return svg_text(fig)


def spectrum_plot(spectrum: np.ndarray, condition_limit: float) -> str:
    """The eigenvalues of M [SI] at each sampled pose, log scale; ≤ 0 marked in red.

    Args:
        spectrum: eigenvalues (S, nv), ascending per pose.
        condition_limit: the largest acceptable condition number (drawn against λmax).
    """
    count = spectrum.shape[0]
    x = np.arange(1, count + 1)
    positive = spectrum[spectrum > 0]
    floor = float(positive.min()) / 10 if positive.size else 1e-12
    with figure(WIDTH, 2.6) as fig:
        ax = fig.add_subplot()
        for column in range(spectrum.shape[1]):
            values = spectrum[:, column]
            shown = np.where(values > 0, values, np.nan)
            ax.scatter(x, shown, s=9, color=GREY if 0 < column < spectrum.shape[1] - 1
                       else BLUE, zorder=2, linewidths=0)
        ax.plot(x, np.where(spectrum[:, 0] > 0, spectrum[:, 0], np.nan), color=BLUE,
                label="smallest λ")
        ax.plot(x, spectrum[:, -1], color=GREY, linewidth=0.8, label="largest λ")
        ax.plot(x, spectrum[:, -1] / condition_limit, color=RED, linestyle="--",
                linewidth=0.9, label=f"largest λ / {condition_limit:g}")
        bad = spectrum[:, 0] <= 0
        if bad.any():
            ax.scatter(x[bad], np.full(int(bad.sum()), floor), marker="v", s=30, color=RED,
                       label="λ ≤ 0: not positive definite", zorder=3)
        log_y(ax)
        ax.set(xlabel="sampled pose", ylabel="eigenvalues of M(q) [SI]",
               title="spectrum of the mass matrix over the sampled poses")
        ax.set_xticks(x if count <= 32 else np.linspace(1, count, 9).round())
        ax.legend(loc="best")
        return svg_text(fig)


def capacity_plot(names: list[str], per_joint: np.ndarray, capacity: float, joint: str,
                  mass: float) -> str:
    """The largest payload [kg] each joint can hold over the sampled poses, as bars.

    Args:
        names: joints; per_joint: their capacities [kg] (inf: the payload loads it not).
        capacity: the robot's (the smallest) [kg], limited by `joint`.
        mass: the payload assessed [kg].
    """
    finite = np.isfinite(per_joint)
    top = max(float(per_joint[finite].max(initial=0.0)), mass, capacity, 1e-9) * 1.15
    height = max(1.6, 0.28 * len(names) + 0.8)
    with figure(WIDTH, height) as fig:
        ax = fig.add_subplot()
        y = np.arange(len(names))[::-1]
        colors = [RED if name == joint else BLUE for name in names]
        ax.barh(y, np.where(finite, per_joint, 0.0), color=colors, height=0.6)
        for yi, value, ok in zip(y, per_joint, finite, strict=True):
            ax.text(min(value, top) if ok else 0.0, yi, f" {value:.4g} kg" if ok
                    else " not loaded by the payload", va="center", fontsize=7)
        ax.axvline(mass, color=ORANGE, linestyle="--", linewidth=1.0,
                   label=f"payload assessed: {mass:g} kg")
        ax.set_yticks(y, [plain(name) for name in names])
        ax.set_xlim(0, top * 1.25)
        ax.set(xlabel="largest payload within the effort limit [kg]",
               title=plain(f"payload capacity: {capacity:.4g} kg, limited by {joint}"))
        ax.grid(axis="y", visible=False)
        ax.legend(loc="lower right")
        return svg_text(fig)
