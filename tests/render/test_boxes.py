"""Cell widths of the plain-text tables, against unicodedata's tables."""

import unicodedata

import pytest

from robodyn.render.boxes import draw, width

from support import DATA


def cells(text):
    """The width by the Unicode tables: combining marks none, East Asian wide two."""
    return sum(0 if unicodedata.combining(char) else
               2 if unicodedata.east_asian_width(char) in ("W", "F") else 1 for char in text)


def test_latin_and_greek_are_one_cell_each_as_the_fast_path_assumes():
    from robodyn.render.boxes import _ONE_CELL

    assert set("τωΩα·²é") <= _ONE_CELL
    assert all(cells(char) == 1 for char in _ONE_CELL)
    assert width("".join(sorted(_ONE_CELL))) == len(_ONE_CELL)


@pytest.mark.parametrize("text", ["", "τ [N·m]", "q̈ [rad/s²]", "関節 τ", "ｆｕｌｌ", "a\u0301b",
                                  "Ж\u0483", "😀 x"])
def test_widths_are_the_unicode_tables(text):
    assert width(text) == cells(text)


def test_columns_line_up_with_wide_and_combining_text():
    table = draw(["joint", "τ"], [["関節", "1 N·m"], ["q̈", "2 N·m"]]).splitlines()
    assert len({width(line) for line in table}) == 1


def _results():
    """Tables of every shape: terms of a 6-axis arm, mixed units, matrices, a run summary."""

    from robodyn.api import load

    ir6, scara = load("ir6"), load("scara")
    swing = DATA / "swing.csv"
    runs = [load("pendulum").inverse_trajectory(str(swing))]
    return [ir6.inverse(q="0, -90 deg, 90 deg, 0, 0, 0", qdd=[1, 1, 1, 0, 0, 0], terms=True),
            scara.inverse(q="0 0 0.1 0", qdd="1 1 1 1", terms=True),
            ir6.forward(q=[0] * 6, tau=[0] * 6), *runs]


@pytest.mark.parametrize("limit", [40, 60, 80, 120])
def test_tables_fit_the_terminal_and_keep_every_number(limit):
    """At 40/60/80/120 columns no line is wider, and every number of the full-width table
    is still there, whole."""
    import re

    from robodyn.render.table import render_table

    number = re.compile(r"-?\d+(?:\.\d+)?(?:e[+-]?\d+)?")
    for result in _results():
        full, narrow = render_table(result, 10_000), render_table(result, limit)
        assert max(cells(line) for line in narrow.splitlines()) <= limit, narrow
        tokens = sorted(number.findall(narrow))
        for value in number.findall(full):
            assert value in tokens, (value, narrow)
            tokens.remove(value)


def test_piped_tables_keep_their_full_width(monkeypatch):
    """Not on a terminal (a pipe, a file), the width is not limited, COLUMNS or not: the
    bytes are the same everywhere."""
    import io
    import sys

    from robodyn.render.boxes import terminal_width

    monkeypatch.setenv("COLUMNS", "40")
    monkeypatch.setattr(sys, "stdout", io.StringIO())
    assert terminal_width() is None


def test_a_terminal_gives_its_width(monkeypatch):
    """On a terminal the table fits COLUMNS (or the terminal's size)."""
    import io
    import sys

    from robodyn.render.boxes import terminal_width

    class Terminal(io.StringIO):
        def isatty(self):
            return True
    monkeypatch.setenv("COLUMNS", "63")
    monkeypatch.setattr(sys, "stdout", Terminal())
    assert terminal_width() == 63


def test_a_table_written_to_a_file_keeps_its_full_width(monkeypatch):
    """With -o FILE the table in the file is the full table even when stdout is a
    narrow terminal; only what goes to the terminal is fitted."""
    import robodyn
    import robodyn.render.table as table
    from robodyn.render import calculation_renderer

    result = robodyn.load("ir6").inverse(q=[0, -1.5, 1.5, 0, 0, 0], qdd=[1, 1, 1, 0, 0, 0],
                                         terms=True)
    full = calculation_renderer("table", "-")(result)
    monkeypatch.setattr(table, "terminal_width", lambda: 40)
    assert max(cells(line) for line in calculation_renderer("table")(result).splitlines()) <= 40
    assert calculation_renderer("table", "tau.txt")(result) == full
    assert max(cells(line) for line in full.splitlines()) > 40


def _rich(headings, rows, right):
    """The same table drawn by rich (box.HEAVY_HEAD, no colour, no width limit)."""
    import io

    from rich import box
    from rich.console import Console
    from rich.table import Table

    table = Table(box=box.HEAVY_HEAD)
    for heading, flush in zip(headings, right, strict=True):
        table.add_column(heading, justify="right" if flush else "left")
    for row in rows:
        table.add_row(*row)
    out = io.StringIO()
    Console(width=10_000, color_system=None, file=out, highlight=False).print(table)
    return out.getvalue()


@pytest.mark.parametrize(("headings", "rows"), [
    (["joint", "τ [N·m]", "g(q)"], [["shoulder", "1.5", "-2"], ["関節", "10.25", "0"]]),
    (["name", "type", "lower", "upper"], [["wrist_3", "revolute", "-6.28319", "6.28319"]]),
])
def test_the_boxes_are_rich_heavy_head_tables(headings, rows):
    """The box table (drawn without rich, which costs ~40 ms of start-up: benchmarks/
    startup.py) is rich's HEAVY_HEAD table, byte for byte (where no heading is wider than
    its cells: rich then wraps the heading, robodyn widens the column)."""
    right = [index > 0 for index in range(len(headings))]
    assert draw(headings, rows) == _rich(headings, rows, right)
