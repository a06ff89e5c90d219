"""identify --report: the HTML and Markdown reports with their plots, the same bytes for
the same runs, valid HTML that Chromium opens without errors, no report over an input."""

from __future__ import annotations

from html.parser import HTMLParser
from typing import ClassVar

import numpy as np
import pytest
from click.testing import CliRunner
from lxml import etree

from robodyn.cli import cli
from robodyn.render.identification_plots import amplitude_spectrum
from support_identify import IR6, noisy_run, perturbed, truth_of

import support_plots

PLOTS = {"torque-fit", "torque-holdout", "spectrum-fit", "spectrum-holdout", "links",
         "joints"}
TITLES = ("Measured and predicted torque, on the fitted runs",
          "Measured and predicted torque, on the held-out part",
          "Amplitude spectrum of the residual, on the fitted runs",
          "Link parameters, URDF → identified",
          "Friction, armature and offset, URDF → identified")


def _identify(folder, *extra: str):
    """robodyn identify ir6 on the folder's run, with `extra` options."""
    return CliRunner().invoke(cli, ["identify", "ir6", "--trajectory", str(folder / "fit.csv"),
                                    "--format", "json", *extra])


@pytest.fixture(scope="module")
def reports(tmp_path_factory):
    """A perturbed ir6's run identified twice into an HTML report and once into Markdown
    (the second page drawn afresh, since the two pages' bytes are compared; the Markdown
    report's plots are the first page's)."""
    folder = tmp_path_factory.mktemp("identify-report")
    rng = np.random.default_rng(12)
    truth = truth_of(perturbed(IR6.read_text(), rng), rng)
    noisy_run(folder / "fit.csv", truth, rng, seconds=20, rate=100)
    for name, plots in (("a.html", support_plots.shared), ("b.html", support_plots.fresh),
                        ("a.md", support_plots.shared)):
        with plots():
            done = _identify(folder, "--report", str(folder / name))
        assert done.exit_code == 0, done.output
    return folder


def test_html_report_has_every_plot_with_its_title(reports):
    """The page holds the six plots (torque and spectrum on both parts, links, joints),
    each an inline SVG with its title, and the tables with standard errors."""
    html = (reports / "a.html").read_text()
    ids = {key for key in PLOTS if f'id="plot-{key}"' in html}
    assert ids == PLOTS
    assert html.count("<svg ") == len(PLOTS)
    for title in TITLES:
        assert title in html
    assert "±" in html and "kept from the prior" in html


def test_markdown_report_links_its_svg_plots(reports):
    """FILE.md links one SVG per plot in FILE-plots/, each a well-formed SVG document."""
    text = (reports / "a.md").read_text()
    svgs = sorted((reports / "a-plots").glob("*.svg"))
    assert {p.stem for p in svgs} == PLOTS
    for svg in svgs:
        assert f"a-plots/{svg.name}" in text
        assert etree.fromstring(svg.read_bytes()).tag.endswith("svg")
    assert "## Parameter changes" in text


def test_same_runs_give_the_same_bytes(reports):
    """Two identifications of one run write byte-identical reports (no date, no wall
    time, fixed SVG ids)."""
    assert (reports / "a.html").read_bytes() == (reports / "b.html").read_bytes()


class _Balance(HTMLParser):
    """Every element closed in the order opened (void elements excepted)."""

    VOID: ClassVar[set[str]] = {"meta", "br", "hr", "img", "input", "link", "path", "use",
                                "rect", "stop", "circle", "line", "polyline", "polygon",
                                "ellipse", "image"}

    def __init__(self) -> None:
        super().__init__()
        self.open: list[str] = []
        self.errors: list[str] = []

    def handle_starttag(self, tag, attrs):
        if tag not in self.VOID:
            self.open.append(tag)

    def handle_startendtag(self, tag, attrs):
        pass

    def handle_endtag(self, tag):
        if tag in self.VOID:
            return
        if not self.open or self.open[-1] != tag:
            self.errors.append(f"</{tag}> closes {self.open[-1:] or 'nothing'}")
        else:
            self.open.pop()


def test_html_is_well_formed(reports):
    """The page starts with <!DOCTYPE html>, and its elements nest (every one closed)."""
    html = (reports / "a.html").read_text()
    assert html.startswith("<!DOCTYPE html>")
    checker = _Balance()
    checker.feed(html)
    assert checker.errors == [] and checker.open == []


def test_chromium_opens_it_without_errors(browser, reports):
    """Headless Chromium loads the page with no console message of error or warning
    level, no exception, nothing fetched, and every plot drawn at a readable size."""
    page_file = reports / "a.html"
    with browser.page() as page:
        page.call("Runtime.enable")
        page.call("Log.enable")
        page.open(page_file)
        assert page.requests() == [page_file.resolve().as_uri()]
        problems = [e for e in page.events
                    if e.get("method") == "Runtime.exceptionThrown"
                    or (e.get("method") == "Runtime.consoleAPICalled"
                        and e["params"]["type"] in ("error", "warning", "assert"))
                    or (e.get("method") == "Log.entryAdded"
                        and e["params"]["entry"]["level"] in ("error", "warning"))]
        assert problems == []
        for key in PLOTS:
            (box,) = page.box(f"#plot-{key} svg")
            assert box["width"] > 300 and box["height"] > 100, key


def test_report_over_an_input_is_refused(reports):
    """--report naming the run exits 3 with one line, the run untouched; a .txt report
    is a usage error (exit 2)."""
    run = reports / "fit.csv"
    before = run.read_bytes()
    assert (reports / "a.html").is_file()  # the fixture's report beside the run was fine
    refused = CliRunner().invoke(cli, ["identify", "ir6", "--trajectory", str(run),
                                       "--report", str(run)])
    assert refused.exit_code == 2  # .csv is no report suffix
    link = reports / "fit-link.md"
    link.symlink_to(run)
    refused = CliRunner().invoke(cli, ["identify", "ir6", "--trajectory", str(run),
                                       "--report", str(link)])
    assert refused.exit_code == 3, refused.output
    assert refused.output.startswith("Error: ") and refused.output.count("\n") == 1
    assert run.read_bytes() == before


def test_amplitude_spectrum_of_a_sine_is_its_amplitude():
    """A sine of amplitude 0.3 at 5 Hz plus an offset 0.2, sampled at uneven times,
    shows 0.3 at 5 Hz and 0.2 at 0 Hz (closed form)."""
    rng = np.random.default_rng(0)
    t = np.cumsum(rng.uniform(0.009, 0.011, 4000))
    t = t - t[0]
    f, a = amplitude_spectrum(t, 0.2 + 0.3 * np.sin(2 * np.pi * 5.0 * t))
    peak = int(np.argmax(a[1:])) + 1
    assert f[peak] == pytest.approx(5.0, abs=f[1])
    assert a[0] == pytest.approx(0.2, rel=0.02)
    assert a[peak - 1:peak + 2].max() == pytest.approx(0.3, rel=0.15)


def test_cli_report_suffixes_are_the_reports():
    """--report accepts exactly the suffixes the report writer knows."""
    from robodyn.cli.identify import REPORT_SUFFIXES
    from robodyn.reports.pages import FORMATS

    assert set(REPORT_SUFFIXES) == set(FORMATS)
