"""Cell widths of the plain-text tables, against unicodedata's tables."""

import unicodedata

import pytest

from robodyn.render.boxes import draw, width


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
