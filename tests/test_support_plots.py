"""The suite's memo of report plots (support_plots): it answers with the bytes a drawing
of the same inputs gives, draws again for other inputs or when inactive, and wraps every
plot a report draws, where the reports call it."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.render import identification_plots, joint_plots, plots
from robodyn.reports import diagnostics, holding

import support_plots

pytestmark = pytest.mark.skipif(not support_plots.memoized(plots.spectrum_plot),
                                reason="ROBODYN_FRESH_PLOTS=1: no memo installed")


def test_the_memo_gives_the_drawings_bytes_and_draws_new_inputs(monkeypatch):
    saved: list[int] = []
    real = plots.svg_text
    monkeypatch.setattr(plots, "svg_text", lambda fig: saved.append(1) or real(fig))
    spectrum = np.array([[0.5, 2.0], [0.25, 3.0 + np.random.default_rng().random()]])
    monkeypatch.setattr(support_plots, "active", True)
    first = plots.spectrum_plot(spectrum, 1e4)
    again = plots.spectrum_plot(spectrum.copy(), 1e4)  # equal inputs: not drawn
    assert first == again and len(saved) == 1
    changed = plots.spectrum_plot(spectrum * 2, 1e4)
    assert changed != first and len(saved) == 2
    monkeypatch.setattr(support_plots, "active", False)
    assert plots.spectrum_plot(spectrum, 1e4) == first and len(saved) == 3
    direct = plots.spectrum_plot.__wrapped__(spectrum, 1e4)  # type: ignore[attr-defined]
    assert direct == first and len(saved) == 4


def test_every_plot_is_wrapped_where_the_reports_call_it():
    assert support_plots.install() == []  # installed once, by conftest
    for module in (plots, joint_plots, identification_plots):
        for name, value in vars(module).items():
            if name.endswith("_plot") and callable(value):
                assert support_plots.memoized(value), (module.__name__, name)
    assert diagnostics.spectrum_plot is plots.spectrum_plot
    assert holding.holding_plot is joint_plots.holding_plot
    assert support_plots.memoized(holding.capacity_plot)
    assert not support_plots.memoized(plots.spectrum_plot.__wrapped__)  # type: ignore[attr-defined]
