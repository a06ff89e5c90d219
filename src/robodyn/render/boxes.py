"""Box-drawn tables in plain text, as fast to import as a module can be.

The calculation commands print one small table and exit; rich costs ~40 ms to import for
it, a tenth of the whole run. This draws the same heavy-headed box (┏━┳┓ ┃ ┡━╇┩ │ └─┴┘)
with widths measured as a terminal shows them (combining marks take no cell, East Asian
wide characters two).
"""

from __future__ import annotations

from collections.abc import Sequence

# Latin and the Greek letters ("τ [N·m]") take one cell each (tests/render/test_boxes.py
# checks it against unicodedata, whose import the common tables so avoid).
_ONE_CELL = frozenset(chr(code) for code in (*range(0x300), *range(0x391, 0x3A2),
                                             *range(0x3A3, 0x3CA)))


def width(text: str) -> int:
    """The cells a string takes on a terminal."""
    if _ONE_CELL.issuperset(text):
        return len(text)
    import unicodedata  # only for other text: its import costs start-up time

    cells = 0
    for char in text:
        if unicodedata.combining(char):
            continue
        cells += 2 if unicodedata.east_asian_width(char) in ("W", "F") else 1
    return cells


def _pad(text: str, size: int, right: bool) -> str:
    space = " " * (size - width(text))
    return space + text if right else text + space


def draw(headings: Sequence[str], rows: Sequence[Sequence[str]],
         right: Sequence[bool] | None = None, title: str | None = None) -> str:
    """A table: a heavy heading row, a light body; columns right-aligned where asked.

    Args:
        headings: the column titles.
        rows: the cells, one list per row.
        right: per column, whether to right-align (default: all but the first).
        title: a line above the table, or None.
    """
    count = len(headings)
    right = [index > 0 for index in range(count)] if right is None else list(right)
    sizes = [max([width(headings[i])] + [width(row[i]) for row in rows]) for i in range(count)]

    def line(left: str, fill: str, middle: str, end: str) -> str:
        return left + middle.join(fill * (size + 2) for size in sizes) + end

    def cells(values: Sequence[str], bar: str) -> str:
        parts = [f" {_pad(value, size, align)} "
                 for value, size, align in zip(values, sizes, right, strict=True)]
        return bar + bar.join(parts) + bar

    lines = [] if title is None else [title]
    lines += [line("┏", "━", "┳", "┓"), cells(headings, "┃"), line("┡", "━", "╇", "┩")]
    lines += [cells(row, "│") for row in rows]
    lines.append(line("└", "─", "┴", "┘"))
    return "\n".join(lines) + "\n"
