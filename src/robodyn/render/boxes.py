"""Box-drawn tables in plain text, as fast to import as a module can be.

The calculation commands print one small table and exit; rich costs ~40 ms to import for
it, a tenth of the whole run. This draws the same heavy-headed box (┏━┳┓ ┃ ┡━╇┩ │ └─┴┘)
with widths measured as a terminal shows them (combining marks take no cell, East Asian
wide characters two). A table wider than the terminal is drawn vertically (one block per
row, "heading  value" lines), and long lines wrap at spaces, so no line is wider than
the terminal and every number stays whole; piped output keeps its full width, so scripts
and the README's examples see the same bytes on every terminal. Kept for its measured
gain: benchmarks/startup.py (rich's import would be a tenth of a one-off `gravity`);
tests/render/test_boxes.py holds the tables against rich's HEAVY_HEAD tables.
"""

from __future__ import annotations

import os
import sys
from collections.abc import Sequence

from robodyn.errors import inline

# Latin and the Greek letters ("τ [N·m]") take one cell each (tests/render/test_boxes.py
# checks it against unicodedata, whose import the common tables so avoid).
_ONE_CELL = frozenset(chr(code) for code in (*range(0x300), *range(0x391, 0x3A2),
                                             *range(0x3A3, 0x3CA)))


def width(text: str) -> int:
    """The cells a string takes on a terminal."""
    if _ONE_CELL.issuperset(text):
        return len(text)
    import unicodedata  # lazy: only for other text; its import costs start-up time

    cells = 0
    for char in text:
        if unicodedata.combining(char):
            continue
        cells += 2 if unicodedata.east_asian_width(char) in ("W", "F") else 1
    return cells


def terminal_width() -> int | None:
    """The columns of the terminal stdout is (COLUMNS wins), or None when stdout is piped
    or a file: then tables keep their full width. (os.get_terminal_size, which shutil's
    wraps: importing shutil, with its compression modules, is ~1.5 ms of a one-off run.)"""
    try:
        if not sys.stdout.isatty():
            return None
    except (AttributeError, ValueError):
        return None
    columns = int(os.environ.get("COLUMNS", "0") or 0)
    if not columns:
        try:
            columns = os.get_terminal_size(sys.stdout.fileno()).columns or 80
        except (AttributeError, ValueError, OSError):  # no real file (a test's stream)
            columns = 80
    return max(columns, 20)


def wrap(line: str, limit: int | None, indent: str = "  ") -> list[str]:
    """A line as lines of at most `limit` cells, broken at spaces (a word wider than the
    limit is cut); the continuation lines indented."""
    if limit is None or width(line) <= limit:
        return [line]
    lines: list[str] = []
    current = ""
    for word in line.split(" "):
        candidate = f"{current} {word}" if current else (indent if lines else "") + word
        if width(candidate) <= limit:
            current = candidate
            continue
        if current:
            lines.append(current)
        current = indent + word
        while width(current) > limit:  # a word wider than the line: cut it
            cut = limit
            while width(current[:cut]) > limit:
                cut -= 1
            lines.append(current[:cut])
            current = indent + current[cut:]
    lines.append(current)
    return lines


def _vertical(headings: Sequence[str], rows: Sequence[Sequence[str]], title: str | None,
              limit: int) -> str:
    """A table too wide for the terminal: per row its first cell, then 'heading  value'."""
    labels = headings[1:]
    label_size = max((width(label) for label in labels), default=0)
    lines = [] if title is None else wrap(title, limit)
    for row in rows:
        lines += wrap(f"{headings[0]} {row[0]}" if headings[0] else row[0], limit)
        for label, value in zip(labels, row[1:], strict=True):
            text = f"  {_pad(label, label_size, False)}  {value}"
            if width(text) > limit:
                text = f"  {label}: {value}"
            lines += wrap(text, limit, "      ")
    return "\n".join(lines) + "\n"


def escaped(headings: Sequence[str], rows: Sequence[Sequence[str]], title: str | None = None
            ) -> tuple[list[str], list[list[str]], str | None]:
    """Headings, cells and title with control characters (newlines and tabs too) and
    bidi overrides escaped (`errors.inline`), before their widths are measured: the
    escape `\\x1b` takes four cells, a cell stays on its row, and the renderers' final
    `visible` pass then finds nothing to lengthen."""
    return ([inline(str(h)) for h in headings], [[inline(str(c)) for c in row] for row in rows],
            None if title is None else inline(title))


def _pad(text: str, size: int, right: bool) -> str:
    space = " " * (size - width(text))
    return space + text if right else text + space


def draw(headings: Sequence[str], rows: Sequence[Sequence[str]],
         right: Sequence[bool] | None = None, title: str | None = None,
         limit: int | None = None) -> str:
    """A table: a heavy heading row, a light body; columns right-aligned where asked.

    Args:
        headings: the column titles.
        rows: the cells, one list per row.
        right: per column, whether to right-align (default: all but the first).
        title: a line above the table, or None.
        limit: the widest line allowed [cells] (None: any); a wider table is drawn
            vertically.
    """
    headings, rows, title = escaped(headings, rows, title)
    count = len(headings)
    right = [index > 0 for index in range(count)] if right is None else list(right)
    sizes = [max([width(headings[i])] + [width(row[i]) for row in rows]) for i in range(count)]
    if limit is not None and sum(sizes) + 3 * count + 1 > limit:
        return _vertical(headings, rows, title, limit)
    if limit is not None and title is not None and width(title) > limit:
        return "\n".join(wrap(title, limit)) + "\n" + draw(headings, rows, right)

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
