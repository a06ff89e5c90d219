"""render.identification: identify's summary from a hand-made identification whose every
value is chosen so the expected words follow by hand (0.4 → 0.5 ± 0.01, a value the runs
do not determine kept or moved), the table's columns in terminal cells, Markdown that a
CommonMark renderer (markdown-it) shows as the names, and JSON parsed back."""

from __future__ import annotations

import json

import numpy as np
import pytest
from lxml import html
from markdown_it import MarkdownIt

from robodyn.identification.result import (
    BaseParameter,
    Identification,
    JointValues,
    LinkValues,
    Residuals,
)
from robodyn.identification.uncertainty import JointSpread, LinkSpread, Spread
from robodyn.render.boxes import width
from robodyn.render.identification import (
    KEPT,
    MOVED,
    RENDERERS,
    _n,
    _pm,
    render_json,
    render_markdown,
    render_table,
    summary_tables,
)

NAN = float("nan")


def spread(*pairs: tuple[float, bool]) -> Spread:
    return Spread(tuple(e for e, _ in pairs), tuple(d for _, d in pairs))


def identification(joint: str = "shoulder", link: str = "forearm") -> Identification:
    """Two joints (a revolute `joint` measured, a prismatic slide not), one link: the
    shoulder's damping 0.4 → 0.5 ± 0.01, its friction kept at 2, its armature moved to
    0.1 with a combination, the slide without errors."""
    joints = [joint, "slide"]
    fit = Residuals(120, np.array([2.0, NAN]), np.array([4.0, NAN]), np.array([0.5, NAN]),
                    np.array([1.0, NAN]))
    holdout = Residuals(30, np.array([2.5, NAN]), np.array([5.0, NAN]),
                        np.array([0.75, NAN]), np.array([1.5, NAN]))
    shoulder = JointValues(joint, 0.02, (0.4, 0.5), (2.0, 2.0), (0.0, 0.1), (0.0, 0.02),
                           JointSpread(spread((0.01, True)), spread((0.3, False)),
                                       spread((0.05, False)), spread((0.003, True))))
    slide = JointValues("slide", NAN, (1.0, 1.0), (0.0, 0.0), (0.0, 0.0), (0.0, 0.0))
    forearm = LinkValues(link, (2.3, 2.5), ((0.0, 0.0, 0.1), (0.0, 0.0, 0.12)),
                         ((0.01, 0.02, 0.03), (0.01, 0.02, 0.03)), 1e-4, ("tool0",),
                         LinkSpread(spread((0.05, True)),
                                    spread((0.001, True), (0.002, False), (0.004, True)),
                                    spread((0.0, False), (0.0, False), (0.0, False))))
    base = [BaseParameter("m forearm", 2.3, 2.5, 0.05, 2.49, True),
            BaseParameter("Izz forearm + …", 0.03, 0.5, 7.0, 0.031, False)]
    return Identification(
        robot="ir6", source="ir6.urdf", runs=["a.csv", "b.csv"], validation="last 20 %",
        joints=joints, fit=fit, holdout=holdout, joint_values=[shoulder, slide],
        links=[forearm], base=base, condition=1234.5678, prior_weight=0.1, solver="lstsq",
        outputs={"urdf": "ir6.identified.urdf", "report": None}, notes=["a note"],
        prismatic=(False, True))


@pytest.mark.parametrize("value, words", [(None, "—"), (NAN, "—"), (float("inf"), "—"),
                                          (1 / 3, "0.3333"), (12345.0, "1.234e+04"),
                                          (0.0, "0")])
def test_a_number_has_four_digits_and_a_dash_for_none(value, words):
    """Four significant digits; none, NaN or infinite: a dash."""
    assert _n(value) == words


def test_a_value_with_its_error_or_why_it_has_none():
    """No spread: the number; determined: '± σ'; not determined: kept from the prior,
    or (changed at four digits) moved with a combination."""
    assert _pm(0.5, None) == "0.5"
    assert _pm(0.5, spread((0.01, True))) == "0.5 ± 0.01"
    assert _pm(2.0, spread((0.3, False)), old=2.0) == f"2 ({KEPT})"
    assert _pm(2.0, spread((0.3, False)), old=2.00001) == f"2 ({KEPT})"
    assert _pm(0.1, spread((0.05, False)), old=0.0) == f"0.1 ({MOVED})"


def test_the_summary_tables():
    """Residuals of the fit and the held-out part (samples counted, a joint without
    measured torque dashes), joints and links URDF → identified, base parameters with
    the condition number."""
    tables = summary_tables(identification())
    titles = [title for title, _, _ in tables]
    assert titles[0] == "residual τ_meas − τ_model on the fit (120 samples) [N·m]"
    assert titles[1] == "residual on the held-out part (last 20 %, 30 samples) [N·m]"
    assert titles[4] == "base parameters (condition number 1235)"
    assert tables[0][1] == [["shoulder", "2", "0.5", "4", "1"], ["slide", "—", "—", "—", "—"]]
    assert tables[1][1][0] == ["shoulder", "2.5", "0.75", "5", "1.5"]
    assert tables[2][1] == [
        ["shoulder", "0.02", "0.4 → 0.5 ± 0.01", f"2 → 2 ({KEPT})", f"0 → 0.1 ({MOVED})",
         "0 → 0.02 ± 0.003"],
        ["slide", "—", "1 → 1", "0 → 0", "0 → 0", "0 → 0"]]
    assert tables[3][1] == [[
        "forearm", "2.3 → 2.5 ± 0.05", f"0 0 0.1 → 0 ± 0.001, 0 ({KEPT}), 0.12 ± 0.004",
        f"0.01 0.02 0.03 → 0.01 ({KEPT}), 0.02 ({KEPT}), 0.03 ({KEPT})", "0.0001", "tool0"]]
    assert tables[4][1] == [["m forearm", "2.3", "2.5 ± 0.05", "2.49", "yes"],
                            ["Izz forearm + …", "0.03", "0.5 ± 7", "0.031",
                             "no (kept near the URDF)"]]
    assert all(len(row) == len(heads) for _, rows, heads in tables for row in rows)


def test_the_table_aligns_its_columns_in_terminal_cells():
    """Every column of a table starts at the same cell on each of its lines, whatever
    the names (a CJK joint takes two cells a character)."""
    text = render_table(identification(joint="肩関節"))
    lines = text.splitlines()
    assert lines[0] == "identify ir6: a.csv, b.csv"
    start = lines.index("joints: URDF → identified ± standard error")
    heading, rows = lines[start + 1], lines[start + 2:start + 4]
    column = width(heading[:heading.index("noise σ")])
    assert column == width("肩関節") + 2
    assert [width(row[:row.index("0.02") if "0.02" in row else row.index("—")])
            for row in rows] == [column, column]


def test_the_table_ends_with_the_legend_notes_and_files_written():
    """The legend of ± and of kept and moved values, each note, each file written (none
    for an output not asked for)."""
    lines = render_table(identification()).splitlines()
    assert lines[-3].startswith("± one standard error; 'kept from the prior'")
    assert lines[-2:] == ["note: a note", "wrote urdf: ir6.identified.urdf"]


def shown(markdown: str) -> html.HtmlElement:
    """The Markdown as a CommonMark renderer with GitHub's tables shows it."""
    return html.fragment_fromstring(
        MarkdownIt("commonmark").enable("table").render(markdown), create_parent="div")


def test_markdown_tables_show_every_cell_as_its_text():
    """Each table, rendered, has the summary's headings and cells as their text, pipes
    and markup in names included (no tag of theirs is HTML); the notes and the files
    written are items of one list."""
    found = identification(joint="a|b <b>bold</b>", link="<script>x</script>")
    text = render_markdown(found)
    page = shown(text)
    assert page.find(".//h1").text_content() == "identify ir6"
    assert page.find(".//b") is None and page.find(".//script") is None
    tables = page.findall(".//table")
    expected = summary_tables(found)
    assert len(tables) == len(expected)
    for table, (_, rows, heads) in zip(tables, expected, strict=True):
        assert [th.text_content() for th in table.iter("th")] == heads
        assert [[td.text_content() for td in tr.findall("td")]
                for tr in table.find("tbody").findall("tr")] == rows
    assert [li.text_content() for li in page.iter("li")] == [
        "a note", "wrote urdf: ir6.identified.urdf"]  # each its own item


def test_json_is_the_identifications_dict():
    """JSON parses back to `Identification.as_dict()`: NaN as null, names unescaped."""
    found = identification(joint="τ-joint")
    text = render_json(found)
    assert "τ-joint" in text
    assert json.loads(text) == found.as_dict()
    assert json.loads(text)["fit"]["per_joint"][1]["rms_before"] is None


def test_renderers_by_format():
    """--format table, md and json."""
    assert {"table": render_table, "md": render_markdown, "json": render_json} == RENDERERS
