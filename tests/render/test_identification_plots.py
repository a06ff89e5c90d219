"""render.identification_plots: strides and spectra against closed forms (a sine at a
bin's frequency has its amplitude; the Nyquist bin of an even grid has no mirror), bins
that keep every peak, and the plots' axes (read from the matplotlib figure before it is
written) holding the trace's data, titles and units."""

from __future__ import annotations

import numpy as np
import pytest
from lxml import etree

from robodyn.identification.result import Identification, LinkValues, Residuals, Trace
from robodyn.identification.uncertainty import LinkSpread, Spread
from robodyn.render import identification_plots
from robodyn.render.identification_plots import (
    AFTER_LABEL,
    BEFORE_LABEL,
    BINS,
    POINTS,
    amplitude_spectrum,
    binned,
    links_plot,
    spectrum_plot,
    stride,
    torque_plot,
)
from robodyn.render.plots import ORANGE


@pytest.mark.parametrize("total, every", [(0, 1), (1, 1), (POINTS, 1), (POINTS + 1, 2),
                                          (2 * POINTS, 2), (2 * POINTS + 1, 3)])
def test_stride_draws_at_most_points_samples(total, every):
    """The smallest k with ⌈total / k⌉ ≤ POINTS."""
    assert stride(total) == every
    assert len(range(0, total, every)) <= POINTS


@pytest.mark.parametrize("count", [200, 201])
def test_the_spectrum_of_a_sum_of_sines_is_their_amplitudes(count):
    """On a uniform grid of 0.01 s: an offset 0.2 at 0 Hz, a sine 0.3 at a bin's
    frequency and 0.1 in the last bin (the Nyquist cosine of an even grid, whose bin
    has no mirror; a sine at the last bin of an odd one); nothing elsewhere."""
    step = 0.01
    t = step * np.arange(count)
    f_sine = 10 / (count * step)  # bin 10
    last = (count // 2) / (count * step)
    top = np.cos(2 * np.pi * last * t) if count % 2 == 0 else np.sin(2 * np.pi * last * t)
    frequency, amplitude = amplitude_spectrum(t, 0.2 + 0.3 * np.sin(2 * np.pi * f_sine * t)
                                              + 0.1 * top)
    np.testing.assert_allclose(frequency, np.arange(count // 2 + 1) / (count * step),
                               rtol=1e-12)
    expected = np.zeros(count // 2 + 1)
    expected[[0, 10, -1]] = 0.2, 0.3, 0.1
    np.testing.assert_allclose(amplitude, expected, atol=1e-12)


def test_uneven_samples_are_put_on_the_grid_of_their_median_step():
    """Samples at 0, 0.01, 0.02, … with one missing: the grid keeps the median step, and a
    linear residual interpolates exactly (its mean is the 0 Hz value)."""
    t = np.delete(0.01 * np.arange(101), 50)
    frequency, amplitude = amplitude_spectrum(t, 2.0 * t)
    assert len(frequency) == 101 // 2 + 1
    assert frequency[1] == pytest.approx(1 / (101 * 0.01))
    assert amplitude[0] == pytest.approx(1.0)  # the mean of 2t over 0…1 s


@pytest.mark.parametrize("t", [np.array([0.0, 0.1, 0.2]), np.zeros(10)])
def test_too_few_samples_or_no_time_step_is_no_spectrum(t):
    """Fewer than 4 samples, or a median step of 0: empty arrays, not an error."""
    frequency, amplitude = amplitude_spectrum(t, np.ones(len(t)))
    assert frequency.size == amplitude.size == 0


def test_binned_keeps_short_spectra_and_every_bins_peak():
    """Up to BINS points unchanged; more: BINS points, each the largest amplitude of the
    samples from its frequency up to the next (so an isolated peak survives)."""
    frequency = np.linspace(0.0, 50.0, BINS)
    assert binned(frequency, frequency) == (frequency, frequency)
    rng = np.random.default_rng(3)
    frequency = np.linspace(0.0, 50.0, 5 * BINS + 37)
    amplitude = rng.uniform(0.0, 1.0, frequency.size)
    amplitude[1234] = 10.0
    low, peak = binned(frequency, amplitude)
    assert len(low) == len(peak) == BINS and low[0] == frequency[0]
    assert np.all(np.diff(low) > 0) and peak.max() == 10.0
    member = np.searchsorted(low, frequency, side="right") - 1
    for b in range(BINS):
        assert peak[b] == amplitude[member == b].max()


@pytest.fixture
def drawn(monkeypatch):  # type: ignore[no-untyped-def]
    """The figures the plots draw, kept instead of written as SVG."""
    figures = []

    def keep(fig):  # type: ignore[no-untyped-def]
        figures.append(fig)
        return "<svg/>"

    monkeypatch.setattr(identification_plots, "svg_text", keep)
    return figures


def trace(count: int = 2 * POINTS + 1) -> Trace:
    """Two joints over 2 s: the first measured (τ = the URDF's + a 0.3 sine at 5 Hz, the
    identified model exact), the second (prismatic) not measured."""
    t = np.linspace(0.0, 2.0, count)
    after = np.column_stack([np.sin(t), 2.0 * t])
    before = after + np.column_stack([-0.3 * np.sin(2 * np.pi * 5.0 * t), 0.1 + 0 * t])
    measured = np.column_stack([after[:, 0], np.full(count, np.nan)])
    return Trace(t, measured, before, after, count)


def test_torque_plot_draws_every_kth_sample_of_each_model(drawn):
    """A panel per joint titled by its name (mathtext escaped), measured, URDF and
    identified τ at every stride-th sample; no measured line where none was measured
    (said in its title); torque or force by the joint's kind; one legend."""
    data = trace()
    assert torque_plot(data, ["$x$ shoulder", "slide"], [False, True]) == "<svg/>"
    [fig] = drawn
    first, second = fig.axes
    k = stride(len(data.t))
    assert k == 3
    assert first.get_title(loc="left") == r"\$x\$ shoulder"
    assert second.get_title(loc="left") == "slide (not measured)"
    assert [line.get_label() for line in first.lines] == ["measured", BEFORE_LABEL,
                                                         AFTER_LABEL]
    assert [line.get_label() for line in second.lines] == [BEFORE_LABEL, AFTER_LABEL]
    for line, values in zip(first.lines, (data.measured, data.before, data.after),
                            strict=True):
        np.testing.assert_array_equal(line.get_xdata(), data.t[::k])
        np.testing.assert_array_equal(line.get_ydata(), values[::k, 0])
    assert (first.get_ylabel(), second.get_ylabel()) == ("torque [N·m]", "force [N]")
    [legend] = fig.legends
    assert [text.get_text() for text in legend.get_texts()] == ["measured", BEFORE_LABEL,
                                                               AFTER_LABEL]


def test_spectrum_plot_shows_each_models_residual_spectrum(drawn):
    """The URDF's residual (a 0.3 sine at 5 Hz) peaks at 0.3 at 5 Hz; the identified
    model's (none) lies at the 1e-12 floor of the log axis; an unmeasured joint gets
    its title only."""
    data = trace(1001)
    spectrum_plot(data, ["shoulder", "slide"], [False, True])
    [fig] = drawn
    first, second = fig.axes
    assert first.get_yscale() == "log" and first.get_ylabel() == "amplitude [N·m]"
    before, after = first.lines
    peak = int(np.argmax(before.get_ydata()))
    assert before.get_xdata()[peak] == pytest.approx(5.0, abs=0.5)
    assert before.get_ydata()[peak] == pytest.approx(0.3, rel=0.02)
    np.testing.assert_allclose(after.get_ydata(), 1e-12)
    assert len(second.lines) == 0 and second.get_title(loc="left") == "slide (not measured)"


def test_links_plot_draws_urdf_values_and_hollow_kept_ones(drawn):
    """Three panels: the URDF's values as orange squares (COM in mm), the identified
    ones with ±1σ bars, hollow where the runs do not determine them; the links' names
    as ticks."""
    def spread(errors, determined):  # type: ignore[no-untyped-def]
        return Spread(tuple(errors), tuple(determined))

    link = LinkValues("forearm", (2.3, 2.5), ((0.0, 0.0, 0.1), (0.0, 0.0, 0.12)),
                      ((0.01, 0.02, 0.03), (0.01, 0.02, 0.03)), 1e-4, (),
                      LinkSpread(spread([0.05], [True]),
                                 spread([0.001, 0.002, 0.004], [True, False, True]),
                                 spread([0.0] * 3, [False] * 3)))
    empty = Residuals(0, np.zeros(1), np.zeros(1), np.zeros(1), np.zeros(1))
    found = Identification("ir6", "ir6.urdf", [], "", ["j"], empty, empty, [], [link], [],
                           1.0, 0.1, "lstsq")
    links_plot(found)
    [fig] = drawn
    mass, com, principal = fig.axes
    assert [t.get_text() for t in mass.get_xticklabels()] == ["forearm"]
    urdf = [line for line in com.lines if line.get_color() == ORANGE]
    assert sorted(float(line.get_ydata()[0]) for line in urdf) == [0.0, 0.0, 100.0]
    labels = {c.get_label() for c in com.containers}
    assert labels == {"identified ± 1σ", "identified, kept from the prior"}
    assert {c.get_label() for c in principal.containers} == {"identified, kept from the prior"}
    hollow = [c for c in com.containers if c.get_label().endswith("prior")]
    assert [c.lines[0].get_markerfacecolor() for c in hollow] == ["white"]
    assert float(hollow[0].lines[0].get_ydata()[0]) == 0.0  # y, kept, [mm]


def test_the_plot_is_an_svg_document():
    """Written for real: an SVG document of one figure."""
    text = torque_plot(trace(50), ["shoulder", "slide"], [False, True])
    assert etree.fromstring(text.encode()).tag == "{http://www.w3.org/2000/svg}svg"


def test_spectrum_plot_labels_its_log_axes_in_plain_text():
    """The spectrum's log amplitude axis is labelled without mathtext (10⁻³, as every
    other robodyn plot: render.plots.log_y), so the SVG holds no $\\mathdefault label."""
    text = spectrum_plot(trace(1001), ["shoulder", "slide"], [False, True])
    assert "mathdefault" not in text and "$" not in text
    assert "10⁰" in text or "10⁻¹" in text
