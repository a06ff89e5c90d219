"""The terminal table of a calculation: a box per result and matrix, then the footer."""

from __future__ import annotations

from robodyn.render.boxes import draw
from robodyn.render.layout import cells, footer, headings, matrix_rows
from robodyn.results import Result


def render_table(result: Result) -> str:
    """The result as box tables with units in the headings, then facts, notes, inputs."""
    parts = [draw(headings(result), cells(result),
                  title=f"robodyn {result.command}: {result.robot}")]
    for _, (title, matrix) in result.matrices.items():
        names = result.joints[:len(matrix)]
        parts.append(draw(["", *names], matrix_rows(names, matrix), title=title))
    lines = footer(result)
    return "".join(parts) + "".join(f"{line}\n" for line in lines)
