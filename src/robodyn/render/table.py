"""The terminal table of a calculation: a box per result and matrix, then the footer."""

from __future__ import annotations

from robodyn.render.boxes import draw, terminal_width, wrap
from robodyn.render.layout import cells, footer, headings, matrix_rows
from robodyn.results import Result


def render_table(result: Result, width: int | None = None, fit: bool = True) -> str:
    """The result as box tables with units in the headings, then facts, notes, inputs;
    no line wider than `width` cells (default: the terminal's; piped, or `fit` False
    for a file: any width)."""
    limit = terminal_width() if width is None and fit else width
    parts = [draw(headings(result), cells(result),
                  title=f"robodyn {result.command}: {result.robot}", limit=limit)]
    for group in result.groups:
        parts.append(draw(headings(result, group.columns), cells(result, group.columns),
                          title=group.title, limit=limit))
    for _, (title, matrix) in result.matrices.items():
        names = result.joints[:len(matrix)]
        parts.append(draw(["", *names], matrix_rows(names, matrix), title=title,
                          limit=limit))
    lines = [part for line in footer(result) for part in wrap(line, limit)]
    return "".join(parts) + "".join(f"{line}\n" for line in lines)
