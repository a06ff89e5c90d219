"""The Markdown report parsed as a code host would: tables, images that resolve, names
that stay text."""

from __future__ import annotations

from pathlib import Path
from xml.etree import ElementTree as ET

from markdown_it import MarkdownIt

from robodyn.reports.robot_report import report

from support import DATA, EVIL_JOINT, EVIL_LINK

PLOTS = {"spectrum", "energy", "holding", "capacity", "trajectory-tau", "trajectory-qd",
         "trajectory-power"}


def parser() -> MarkdownIt:
    """CommonMark with GitHub's pipe tables, raw HTML allowed (as code hosts sanitise it
    rather than drop it): any HTML the report let through would show up as tokens."""
    return MarkdownIt("commonmark", {"html": True}).enable("table")


def images(tokens) -> list[tuple[str, str]]:  # type: ignore[no-untyped-def]
    """(alt text, src) of every image."""
    found = []
    for token in tokens:
        for child in token.children or []:
            if child.type == "image":
                found.append((child.content, child.attrGet("src")))
    return found


def test_tables_and_plots_are_there_and_resolve(hostile_reports):
    """The page has its tables; each plot is an image whose relative link is an SVG file
    beside it, one per plot, and nothing else is in the plot folder."""
    page = hostile_reports[1]
    tokens = parser().parse(page.read_text())
    headers = [tokens[i + 4].content for i, t in enumerate(tokens) if t.type == "table_open"]
    assert {"severity", "link", "joint", "diagnostic", "energy-drift run"} <= set(headers)
    found = images(tokens)
    assert {Path(src).stem for _, src in found} == PLOTS
    for alt, src in found:
        assert alt and not Path(src).is_absolute()
        target = page.parent / src
        assert ET.parse(target).getroot().tag == "{http://www.w3.org/2000/svg}svg"
    folder = page.parent / "hostile-plots"
    assert {p.name for p in folder.iterdir()} == {f"{key}.svg" for key in PLOTS}


def test_names_stay_text_never_markup(hostile_reports):
    """A link named <script>…</script> and a joint with markup: no HTML token from them,
    and the rendered page shows them escaped."""
    text = hostile_reports[1].read_text()
    tokens = parser().parse(text)
    html_tokens = [t for t in tokens if t.type == "html_block"] + [
        c for t in tokens for c in t.children or [] if c.type == "html_inline"]
    assert html_tokens == []
    rendered = parser().render(text)
    assert "<script" not in rendered and "<b>" not in rendered
    assert "&lt;script&gt;alert(1)&lt;/script&gt;" in rendered
    cells = [c.content for t in tokens for c in t.children or [] if c.type == "text"]
    assert EVIL_LINK in cells and any(EVIL_JOINT in cell for cell in cells)


def test_verdict_is_an_alert_at_the_top(tmp_path):
    """The first block after the title is the verdict, with its reason."""
    source = DATA / "bad_arm.urdf"
    page = tmp_path / "bad.md"
    report(str(source), str(page))
    lines = page.read_text().splitlines()
    assert lines[0] == "# robodyn report: bad_arm"
    quote = [line for line in lines[:12] if line.startswith(">")]
    assert quote[0] == "> [!CAUTION]" and quote[1].startswith("> **ERRORS: 1 error")
    assert any("I003 triangle-inequality" in line for line in quote)


def test_stale_plots_are_removed(tmp_path):
    """Writing a report again leaves only the plots it links in its folder."""
    page = tmp_path / "scara.md"
    folder = tmp_path / "scara-plots"
    folder.mkdir()
    (folder / "old.svg").write_text("<svg/>")
    (folder / "notes.txt").write_text("mine")
    report("scara", str(page))
    assert not (folder / "old.svg").exists() and (folder / "notes.txt").exists()
    assert {p.stem for p in folder.glob("*.svg")} == {"spectrum", "energy", "holding"}


def test_rounding_residuals_print_alike_on_every_install():
    """A residual 1000× below its tolerance is shown as '< tolerance/1000' with no pose:
    its digits and the pose of the largest differ with CPU and BLAS, the report does not."""
    from types import SimpleNamespace

    import numpy as np

    from robodyn.reports.diagnostics import _table

    report = SimpleNamespace(result=SimpleNamespace(findings=[]))

    def rows(residual, where, gradient):
        evidence = {"measured": {"asymmetry": residual, "gravity_gradient_error": gradient},
                    "where": {"asymmetry": np.array(where),
                              "gravity_gradient_error": np.array(where)},
                    "tolerances": {"exact": 1e-9, "gradient": 1e-4}, "gravity": [0, 0, -9.81]}
        return _table(report, evidence).rows

    one, other = rows(4.93e-16, [-1.07, 2.95], 4e-10), rows(6.4e-16, [-5.23, 4.18], 5e-10)
    assert one == other
    assert one[0][2:5] == ["< 1e-12 relative", "≤ 1e-09", "any (rounding)"]
    assert one[1][2] == "< 1e-07 relative"
    judged = rows(2e-10, [0.5, 1.0], 3e-5)  # within 1000× of the tolerance: shown, with pose
    assert judged[0][2] == "2e-10 relative" and judged[0][4] == "q = (0.5, 1)"
