"""The HTML report in headless Chromium: self-contained, every plot drawn, names as text,
the verdict on the first screen, A4 print."""

from __future__ import annotations

import base64

import pytest

from robodyn.reports.robot_report import report

from browser import drawn_fraction
from support import EVIL_JOINT, EVIL_LINK, ROOT

PLOTS = {"spectrum", "energy", "holding", "capacity", "trajectory-tau", "trajectory-qd",
         "trajectory-power"}
LAPTOP = (1366, 768)  # [CSS px]
A4_PRINTABLE = 703  # [CSS px]: 210 mm less the 2 × 12 mm page margins, at 96 px/in


def test_the_page_is_self_contained(hostile_reports):
    """The file itself has no script, no external reference and no <link>/<img>."""
    html = hostile_reports[0].read_text()
    lowered = html.lower()
    assert "<script" not in lowered and "<link" not in lowered and "<img" not in lowered
    assert " src=" not in lowered and "@import" not in lowered and "url(http" not in lowered


def test_nothing_is_fetched_and_no_script_runs(browser, hostile_reports):
    """Chromium requests the page and nothing else; no script element, no dialog."""
    with browser.page() as page:
        page.open(hostile_reports[0])
        assert page.requests() == [hostile_reports[0].resolve().as_uri()]
        assert page.evaluate("document.scripts.length") == 0
        assert page.evaluate("document.querySelectorAll('[src], link, iframe, object, embed')"
                             ".length") == 0
        assert not [e for e in page.events if e.get("method") == "Page.javascriptDialogOpening"]


def test_every_plot_is_present_and_drawn(browser, hostile_reports):
    """Each plot's box, rendered, has drawn pixels (a blank or broken SVG has none)."""
    with browser.page() as page:
        page.open(hostile_reports[0])
        ids = page.evaluate("[...document.querySelectorAll('figure.plot')].map(f => f.id)")
        assert {i.removeprefix("plot-") for i in ids} == PLOTS
        for plot in ids:
            (box,) = page.box(f"#{plot} svg")
            assert box["width"] > 300 and box["height"] > 100, plot
            assert drawn_fraction(page.screenshot(box)) > 0.01, plot


def test_names_from_the_urdf_stay_text(browser, hostile_reports):
    """The link named <script>alert(1)</script> and a joint named with markup and
    mathtext show as the text they are, in the tables."""
    with browser.page() as page:
        page.open(hostile_reports[0])
        cells = page.evaluate("[...document.querySelectorAll('td')].map(c => c.textContent)")
        assert EVIL_LINK in cells and EVIL_JOINT in cells
        assert page.evaluate("document.querySelectorAll('b, script').length") == 0


@pytest.mark.parametrize("robot, level, reason", [
    ("tests/data/bad_arm.urdf", "ERRORS", "I003 triangle-inequality"),
    ("scara", "PASS", "smallest eigenvalue"),
])
def test_verdict_and_its_reason_on_the_first_screen(browser, tmp_path, robot, level, reason):
    """On a laptop screen, the verdict and what decides it are visible without scrolling."""

    source = ROOT / robot if "/" in robot else robot
    page_file = tmp_path / "report.html"
    report(str(source), str(page_file))
    with browser.page() as page:
        page.open(page_file, *LAPTOP)
        (box,) = page.box(".verdict")
        assert box["y"] + box["height"] <= LAPTOP[1]
        text = page.evaluate("document.querySelector('.verdict').innerText")
        assert text.startswith(level) and reason in text


def test_it_prints_on_a4(browser, hostile_reports):
    """In print media at A4's printable width nothing sticks out sideways, and Chromium
    prints it to A4 pages."""
    with browser.page() as page:
        page.open(hostile_reports[0], A4_PRINTABLE, 1000)
        page.call("Emulation.setEmulatedMedia", media="print")
        overflow = page.evaluate("document.documentElement.scrollWidth - window.innerWidth")
        assert overflow <= 0
        pdf = base64.b64decode(page.call("Page.printToPDF", preferCSSPageSize=True)["data"])
        assert pdf.startswith(b"%PDF") and pdf.count(b"/Type /Page\n") + pdf.count(
            b"/Type /Page/") + pdf.count(b"/Type/Page") > 1
