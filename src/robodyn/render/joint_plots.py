"""Per-joint plots for reports: one small panel per joint, against its URDF limits.

Holding torque over each joint's range; a trajectory's τ(t), q̇(t) and power, its
measured τ against the model's, and a simulate run's q(t) against its target. Drawn
with `render.plots` (the module that imports matplotlib); revolute positions are shown
in degrees, prismatic ones in millimetres.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, TypedDict

import numpy as np

from robodyn.render.plots import (
    BLUE,
    ORANGE,
    PANEL,
    band,
    figure,
    keep_visible,
    limit_lines,
    panels,
    plain,
    small_multiples,
    svg_text,
)

if TYPE_CHECKING:
    from matplotlib.artist import Artist
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from robodyn.dynamics.series import Bands, Series


class HoldingEnvelope(TypedDict):
    """What `checks.holding.holding_envelope` returns: per joint (`names`), positions
    (n, grid) [rad] or [m]; the lowest and highest holding torque there (n, grid) [N·m]
    or [N] without and (None without one) with the payload of `mass` [kg]; effort limits
    (NaN: none); whether each joint is prismatic."""

    names: list[str]
    positions: np.ndarray
    bare: tuple[np.ndarray, np.ndarray]
    loaded: tuple[np.ndarray, np.ndarray] | None
    effort: np.ndarray
    prismatic: list[bool]
    mass: float


def _size(count: int) -> tuple[float, float]:
    rows, columns = panels(count)
    return PANEL[0] * columns + 0.2, PANEL[1] * rows + 0.5


def holding_plot(holding: HoldingEnvelope, frame: str | None) -> str:
    """Each joint's holding torque over its range against its effort limit.

    Args:
        holding: the envelope of `checks.holding.holding_envelope`: per joint, the
            lowest and highest holding torque [N·m] or [N] over the other joints'
            sampled poses at each position [rad] or [m], without and with a payload.
        frame: the frame carrying the payload, for the legend.
    """
    names = holding["names"]
    low, high = holding["bare"]
    loaded = holding["loaded"]
    with figure(*_size(len(names))) as fig:
        axes = small_multiples(fig, len(names))
        for j, (ax, name) in enumerate(zip(axes, names, strict=True)):
            prismatic = holding["prismatic"][j]
            x = holding["positions"][j] * (1000.0 if prismatic else 180.0 / np.pi)
            band(ax, x, low[j], high[j], BLUE, "without payload")
            shown = [low[j], high[j]]
            if loaded is not None:
                band(ax, x, loaded[0][j], loaded[1][j], ORANGE,
                     plain(f"with {holding['mass']:g} kg at {frame}"))
                shown += [loaded[0][j], loaded[1][j]]
            limit_lines(ax, holding["effort"][j], "effort limit")
            keep_visible(ax, shown, holding["effort"][j])
            ax.set_title(plain(name), loc="left")
            ax.set_xlabel("position [mm]" if prismatic else "position [deg]")
            ax.set_ylabel("holding force [N]" if prismatic else "holding torque [N·m]")
        _legend(fig, axes)
        return svg_text(fig)


def trajectory_plot(series: Series, quantity: str, limits: np.ndarray,
                    prismatic: list[bool]) -> str:
    """A trajectory's τ(t), q̇(t) or power per joint, against the limits.

    Args:
        series: the `dynamics.series.Series` of the run.
        quantity: "tau", "qd" or "power".
        limits: per joint, the effort [N·m] or [N], velocity [rad/s] or [m/s], or
            effort × velocity [W] limit (NaN where the URDF gives none).
        prismatic: per joint, whether it is prismatic (for the units).
    """
    names = series.names
    time = series.time
    low, high = series.band(quantity)
    label = LABELS[quantity] + (" (min–max per bucket)" if not series.exact else "")
    with figure(*_size(len(names))) as fig:
        axes = small_multiples(fig, len(names))
        for j, (ax, name) in enumerate(zip(axes, names, strict=True)):
            band(ax, time, low[:, j], high[:, j], BLUE, label)
            limit_lines(ax, limits[j], _limit_label(quantity))
            keep_visible(ax, [low[:, j], high[:, j]], limits[j])
            ax.set_title(plain(name), loc="left")
            ax.set_xlabel("t [s]")
            ax.set_ylabel(_unit_label(quantity, prismatic[j]))
        _legend(fig, axes)
        return svg_text(fig)


def measured_plot(series: Series, prismatic: list[bool]) -> str:
    """A recorded run's measured τ against the model's τ [N·m] or [N] per joint, over
    time, each panel's range the data's (the τ(t) plot has them against the limits).

    Args:
        series: the `dynamics.series.Series` of the run, with "tau_measured" (NaN for
            joints without a measured torque).
        prismatic: per joint, whether it is prismatic (for the units).
    """
    model = series.band("tau")
    measured = series.band("tau_measured")
    shown = [(model, BLUE, MODEL_LABEL, ""), (measured, ORANGE, MEASURED_LABEL, "not measured")]
    return _over_time(series, shown, np.full(len(prismatic), np.nan),
                      [_unit_label("tau", p) for p in prismatic], None)


def targets_plot(bands: Bands, prismatic: list[bool]) -> str:
    """A simulate run's q(t) against the controller's target qref(t) per joint, in
    degrees (revolute) or millimetres (prismatic).

    Args:
        bands: the `dynamics.series.Bands` of "q" and "qref" [rad] or [m] (NaN for
            joints without a target).
        prismatic: per joint, whether it is prismatic.
    """
    factor = np.where(prismatic, 1000.0, 180.0 / np.pi)
    q = tuple(values * factor for values in bands.band("q"))
    qref = tuple(values * factor for values in bands.band("qref"))
    shown = [(q, BLUE, r"$q(t)$", ""), (qref, ORANGE, r"target $q_\mathrm{ref}(t)$", "no target")]
    return _over_time(bands, shown, np.full(len(prismatic), np.nan),
                      ["position [mm]" if p else "position [deg]" for p in prismatic], None)


Shown = tuple[tuple[np.ndarray, np.ndarray], str, str, str]


def _over_time(bands: Bands, shown: list[Shown], limits: np.ndarray, ylabels: list[str],
               limit_label: str | None) -> str:
    """Small multiples of quantities over time per joint, against ±limits (None: none).

    Args:
        bands: what has `names`, `time` [s] and `exact` (a `Series` or `Bands`).
        shown: per quantity, its (low, high) bands (B, n), colour, legend label, and
            what a panel's title says when the joint has none of it (all NaN).
        limits: per joint, the ± limit drawn (NaN for none); ylabels: per joint.
        limit_label: the limit's legend label; None keeps the y range to the data.
    """
    suffix = " (min–max per bucket)" if not bands.exact else ""
    with figure(*_size(len(bands.names))) as fig:
        axes = small_multiples(fig, len(bands.names))
        for j, (ax, name) in enumerate(zip(axes, bands.names, strict=True)):
            drawn, absent = [], []
            for (low, high), color, label, missing in shown:
                if np.isfinite(low[:, j]).any():
                    band(ax, bands.time, low[:, j], high[:, j], color, label + suffix)
                    drawn += [low[:, j], high[:, j]]
                elif missing:
                    absent.append(missing)
            if limit_label is None:
                _data_range(ax, drawn)
            else:
                limit_lines(ax, limits[j], limit_label)
                keep_visible(ax, drawn, limits[j])
            ax.set_title(plain(name) + "".join(f" ({why})" for why in absent), loc="left")
            ax.set_xlabel("t [s]")
            ax.set_ylabel(ylabels[j])
        _legend(fig, axes)
        return svg_text(fig)


def _data_range(ax: Axes, values: list[np.ndarray]) -> None:
    """Y limits around the data with a margin, never zoomed into rounding noise (a span
    below 1e-9 of the largest value, or of 1, is widened to ±1)."""
    data = np.concatenate([v[np.isfinite(v)] for v in values] + [np.empty(0)])
    low, high = (float(data.min()), float(data.max())) if data.size else (0.0, 0.0)
    span = high - low
    if span <= 1e-9 * max(abs(low), abs(high), 1.0):
        middle = 0.5 * (low + high)
        ax.set_ylim(middle - 1.0, middle + 1.0)
        return
    ax.set_ylim(low - 0.08 * span, high + 0.08 * span)


MODEL_LABEL = r"$\tau_\mathrm{model}(t)$"
MEASURED_LABEL = r"$\tau_\mathrm{meas}(t)$"
LABELS = {"tau": r"$\tau(t)$", "qd": r"$\dot q(t)$", "power": r"$\tau\,\dot q(t)$"}


def _limit_label(quantity: str) -> str:
    return {"tau": "effort limit", "qd": "velocity limit",
            "power": "effort × velocity limit"}[quantity]


def _unit_label(quantity: str, prismatic: bool) -> str:
    if quantity == "tau":
        return "force [N]" if prismatic else "torque [N·m]"
    if quantity == "qd":
        return "speed [m/s]" if prismatic else "speed [rad/s]"
    return "power [W]"


def _legend(fig: Figure, axes: list[Axes]) -> None:
    """One legend for all panels, above them (each label once)."""
    seen: dict[str, Artist] = {}
    for ax in axes:
        for handle, text in zip(*ax.get_legend_handles_labels(), strict=True):
            seen.setdefault(text, handle)
    if seen:
        fig.legend(list(seen.values()), list(seen), loc="outside upper center",
                   ncols=min(len(seen), 4), frameon=False)
