"""Plots: deterministic SVG bytes, names that are never markup or mathtext."""

from __future__ import annotations

import re
import subprocess
import sys
from xml.etree import ElementTree as ET

import numpy as np
import pytest

from robodyn.render import plots
from robodyn.render.plots import (
    capacity_plot,
    energy_plot,
    plain,
    plain_log_label,
    spectrum_plot,
)

SVG = "{http://www.w3.org/2000/svg}"
MAKE = """
import sys
from robodyn.reports.robot_report import report
report("ir6", sys.argv[1], payload=__import__("robodyn.model").model.Payload(2.0))
"""


def test_reports_are_byte_identical_across_processes(tmp_path, monkeypatch):
    """The same report made by another Python process (its own hash seed, none of this
    one's state) as by this one: the same bytes, page and plots."""
    from robodyn.model import Payload
    from robodyn.reports.robot_report import report

    folders = [tmp_path / "child", tmp_path / "here"]
    for folder in folders:
        folder.mkdir()
    child = subprocess.Popen([sys.executable, "-c", MAKE, "ir6.md"], cwd=folders[0],
                             stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:  # this process's report while the child makes its own
        monkeypatch.chdir(folders[1])
        report("ir6", "ir6.md", payload=Payload(2.0))
    finally:
        stderr = child.communicate(timeout=600)[1]
    assert child.returncode == 0, stderr.decode(errors="replace")
    outputs = [{p.relative_to(folder): p.read_bytes()
                for p in sorted(folder.rglob("*")) if p.is_file()} for folder in folders]
    assert outputs[0] == outputs[1] and len(outputs[0]) == 5


def test_svg_has_no_metadata_date_or_random_ids():
    """matplotlib's metadata (date, creator, version) is left out; ids come from a salt."""
    t = np.linspace(0, 1, 11)
    svg = energy_plot(t, t**2, -t, 1e-4, 1.0)
    assert "<metadata" not in svg and "Matplotlib v" not in svg and "dc:date" not in svg
    assert svg == energy_plot(t, t**2, -t, 1e-4, 1.0)


def test_hostile_names_are_text_in_the_svg():
    """Names with markup, dollars (mathtext) and a comment end: the SVG still parses, has
    no element from them, and matplotlib drew them as text."""
    names = ["<script>alert(1)</script>", "$\\frac{1}{0}$", "a --> b"]
    svg = capacity_plot(names, np.array([1.0, np.inf, 2.0]), 1.0, names[0], 0.5)
    root = ET.fromstring(svg)
    tags = {element.tag.removeprefix(SVG) for element in root.iter()}
    assert "script" not in tags and not tags - {"svg", "defs", "style", "g", "path", "use",
                                                "clipPath", "rect"}
    assert "alert(1)" in svg  # in the comment matplotlib writes before each text
    assert plain("$5 \\$") == "\\$5 \\\\$"


def test_log_axes_are_labelled_without_mathtext():
    """The drift and spectrum plots' log labels are plain text (10⁻⁴), not mathtext
    (whose parsing took a third of a report's drawing), and say what matplotlib says."""
    t = np.linspace(0, 1, 11)
    svgs = [energy_plot(t, t**2, -t, 1e-4, 1.0),
            spectrum_plot(np.array([[1e-3, 2.0], [2e-3, 5.0]]), 1e6)]
    for svg in svgs:
        assert "mathdefault" not in svg and "$" not in svg
    labels = set(re.findall(r"<!-- (.*?) -->", svgs[0]))
    assert {"10⁻⁴", "10⁻¹⁶"} <= labels


@pytest.mark.parametrize(("top", "minor"), [(10.0, True), (1e3, True), (1.1e3, False),
                                            (1e5, False)])
def test_log_axes_have_minor_ticks_over_at_most_three_decades(top, minor):
    """Minor ticks (2–9 × 10ᵏ) where the axis spans ≤ 3 decades, as matplotlib places
    them there; none over more (unlabelled marks, most of a spectrum's drawing time)."""
    from matplotlib.ticker import LogLocator

    with plots.figure(3.0, 2.0) as fig:
        ax = fig.add_subplot()
        plots.log_y(ax)
        ax.plot([0.0, 1.0], [1.0, top])
        ax.set_ylim(1.0, top)
        ours = list(ax.yaxis.get_minorticklocs())
        ax.yaxis.set_minor_locator(LogLocator(10.0, subs="auto"))
        theirs = list(ax.yaxis.get_minorticklocs())
    assert len(theirs) > 0
    assert ours == (theirs if minor else [])


def test_plain_log_labels_match_matplotlibs_mathtext():
    """Each form of matplotlib's scientific log label becomes the same number in text."""
    from matplotlib.ticker import LogFormatterSciNotation

    major, minor = LogFormatterSciNotation(10.0), LogFormatterSciNotation(
        10.0, labelOnlyBase=False)
    assert plain_log_label(major(1e-4)) == "10⁻⁴"
    assert plain_log_label(major(1e12)) == "10¹²"
    assert plain_log_label(major(1.0)) == "10⁰"
    assert plain_log_label(minor(3e-7)) == "3×10⁻⁷"
    assert plain_log_label(minor(2e5)) == "2×10⁵"
    assert plain_log_label("position [deg]") == "position [deg]"


def _holding(scale: float) -> dict:
    """A holding envelope of four joints with torques of about `scale` [N·m]."""
    positions = np.tile(np.linspace(-1.0, 1.0, 41), (4, 1))
    low, high = -scale * np.abs(np.sin(3 * positions)), scale * (1 + np.cos(positions))
    return {"names": ["a", "b", "c", "d"], "positions": positions, "bare": (low, high),
            "loaded": None, "effort": np.full(4, np.nan), "prismatic": [False] * 4,
            "mass": 0.0}


@pytest.mark.parametrize("scale", [1.0, 1e-8, 1e8])
def test_titles_are_placed_as_matplotlib_places_them(monkeypatch, scale):
    """Titles at the axes' top (placed once) give the bytes of matplotlib's automatic
    placement, also when a y multiplier (1e-8, 1e8) sits above the axes and lifts them."""
    from robodyn.render.joint_plots import holding_plot

    t = np.linspace(0, 1, 11)
    fixed = [holding_plot(_holding(scale), None),
             energy_plot(t, scale * t**2, -scale * t, 1e-4, scale)]
    monkeypatch.setitem(plots._STYLE, "axes.titley", None)  # matplotlib's default
    assert fixed == [holding_plot(_holding(scale), None),
                     energy_plot(t, scale * t**2, -scale * t, 1e-4, scale)]


@pytest.mark.parametrize("values", [[0.0, 1.0], [1e-8, 3e-8], [1e8, 5e8], [1000.0, 1000.001],
                                    [-2e-9, 7e-9]])
def test_an_offset_is_seen_as_updating_the_ticks_shows_it(values):
    """Whether a y multiplier or offset sits above the axes is decided from the
    formatter's offset for the locator's ticks, without updating every tick: the same
    answer as after matplotlib updates the tick labels."""
    with plots.figure(3.0, 2.0) as fig:
        ax = fig.add_subplot()
        ax.plot([0.0, 1.0], values)
        ours = plots._above(ax)
        ax.yaxis.get_majorticklabels()  # matplotlib's update of the ticks and the offset
        offset = ax.yaxis.get_major_formatter().get_offset()
    assert ours == bool(offset)
    assert ours == (values[0] != 0.0)
