"""render.markdown: a calculation as Markdown, read back through a CommonMark renderer
with GitHub's tables (markdown-it): every heading and cell as the result's text (names
with markup and pipes included), numbers right-aligned, the two-link arm's mass matrix
against its closed form."""

from __future__ import annotations

import math

import numpy as np
import pytest
from lxml import html
from markdown_it import MarkdownIt

from robodyn.calc.loading import load
from robodyn.render.layout import cells, footer, headings
from robodyn.render.markdown import render_markdown
from robodyn.results import ColumnGroup, Result, column, format_number
from robodyn.values.units import FORCE, TORQUE


def shown(markdown: str) -> html.HtmlElement:
    """The Markdown as a CommonMark renderer with GitHub's tables shows it."""
    return html.fragment_fromstring(
        MarkdownIt("commonmark").enable("table").render(markdown), create_parent="div")


def read(table: html.HtmlElement) -> tuple[list[str], list[list[str]]]:
    """A rendered table's headings and rows, as text."""
    heads = [th.text_content() for th in table.iter("th")]
    rows = [[td.text_content() for td in tr.findall("td")]
            for tr in table.find("tbody").findall("tr")]
    return heads, rows


def test_names_with_markup_and_pipes_are_shown_as_text():
    """A robot, joints, a group and a warning named with tags, entities and pipes: the
    rendered page shows them as written, no tag of theirs is HTML."""
    joints = ["<b>a|b</b>", "c & d"]
    result = Result("gravity", "<i>bot</i>", joints,
                    [column("tau", "τ", [1.5, -2.0], [TORQUE, FORCE])],
                    groups=[ColumnGroup("g", "<u>group</u>",
                                        [column("rms", "rms", [0.5, 0.25], [TORQUE, FORCE])])],
                    warnings=["<b>x</b> over its limit"])
    page = shown(render_markdown(result))
    assert page.find(".//h3").text_content() == "robodyn gravity: <i>bot</i>"
    assert not any(page.iter("b", "i", "u"))
    first, second = page.findall(".//table")
    assert read(first) == (headings(result), cells(result))
    assert read(first)[1][0][0] == "<b>a|b</b>"
    assert read(second) == (headings(result, result.groups[0].columns),
                            cells(result, result.groups[0].columns))
    assert page.find(".//strong").text_content() == "<u>group</u>"
    items = [li.text_content() for li in page.iter("li")]
    assert items == ["warning: <b>x</b> over its limit", *footer(result)]


def test_names_with_emphasis_code_or_link_markup_are_shown_as_written():
    """Joint and robot names holding *, _ at a word's edge, backticks, brackets and a
    backslash render as those characters (no <em>, <code> or <a>), in the table and the
    title; an underscore inside a word (wrist_1) is left as it is, as CommonMark keeps it."""
    joints = ["*wrist*", "_base_", "`j`[1](x)", "a\\b", "wrist_1"]
    result = Result("gravity", "**bot**", joints,
                    [column("tau", "τ", [1.0] * 5, [TORQUE] * 5)])
    text = render_markdown(result)
    page = shown(text)
    assert not any(page.iter("em", "strong", "code", "a"))
    assert page.find(".//h3").text_content() == "robodyn gravity: **bot**"
    _, rows = read(page.find(".//table"))
    assert [row[0] for row in rows] == joints
    assert "| wrist_1 |" in text


def test_numbers_are_right_aligned_and_names_left():
    """The first column left as written, every value column right-aligned."""
    result = Result("gravity", "arm", ["a"], [column("tau", "τ", [1.0], [TORQUE]),
                                              column("m", "m", [2.0], [TORQUE])])
    page = shown(render_markdown(result))
    aligns = [td.get("style") for td in page.find(".//tbody/tr").findall("td")]
    assert aligns == [None, "text-align:right", "text-align:right"]


@pytest.fixture(scope="module")
def arm() -> Result:
    """The two-link arm at q = (0.3, 0.2) with its matrices."""
    return load("two_link_arm").inverse(q="0.3 0.2", matrices=True)


def test_the_mass_matrix_table_is_the_closed_form(arm):
    """M(q) of point masses at the tips (l1 = 1, l2 = 0.8 m, m2 = 0.5 kg, spheres of
    radius 0.05 m) under its title, rows and columns named by the joints."""
    m12 = 0.5 * 0.8**2 + 0.5 * 1.0 * 0.8 * math.cos(0.2) + 0.4 * 0.5 * 0.05**2
    m22 = 0.5 * 0.8**2 + 0.4 * 0.5 * 0.05**2
    page = shown(render_markdown(arm))
    titles = [s.text_content() for s in page.iter("strong")]
    assert titles == ["M(q) [SI]", "C(q, q̇) [SI]"]
    heads, rows = read(page.findall(".//table")[1])
    assert heads == ["", "shoulder", "elbow"]
    assert rows[1] == ["elbow", format_number(m12), format_number(m22)]
    np.testing.assert_allclose([float(v) for v in rows[1][1:]], [m12, m22], rtol=1e-5)
    assert read(page.findall(".//table")[2])[1] == [["shoulder", "0", "0"],
                                                     ["elbow", "0", "0"]]


def test_a_result_without_footer_ends_with_its_table():
    """No warning, fact, note or input: no list after the table."""
    result = Result("gravity", "arm", ["a"], [column("tau", "τ", [1.0], [TORQUE])])
    text = render_markdown(result)
    assert text.splitlines()[-1] == "| a | 1 |" and "\n- " not in text
