"""Terminal output with rich: tables, and a progress bar for long runs.

The only module that imports rich.
"""

from __future__ import annotations

import contextlib
import io
import sys
from collections.abc import Callable, Iterator
from typing import Any

from robodyn.render.layout import cells, headings, info_lines
from robodyn.results import Result, format_number


def _console(file: io.StringIO) -> Any:
    from rich.console import Console

    terminal = sys.stdout.isatty()
    return Console(file=file, width=None if terminal else 120, force_terminal=terminal,
                   highlight=False, soft_wrap=False)


def render_table(result: Result) -> str:
    """The result as a rich table with units in the headings, then facts and notes."""
    from rich.table import Table

    buffer = io.StringIO()
    console = _console(buffer)
    console.print(f"robodyn {result.command}: {result.robot}", style="bold", markup=False)
    table = Table()
    for index, title in enumerate(headings(result)):
        table.add_column(title, justify="left" if index == 0 else "right")
    for row in cells(result):
        table.add_row(*row)
    console.print(table)
    for line in info_lines(result) + result.notes:
        console.print(line, markup=False)
    for _, (title, matrix) in result.matrices.items():
        size = len(matrix)
        grid = Table(title=title, title_justify="left")
        grid.add_column("")
        for name in result.joints[:size]:
            grid.add_column(name, justify="right")
        for i, name in enumerate(result.joints[:size]):
            grid.add_row(name, *(format_number(v) for v in matrix[i]))
        console.print(grid)
    return buffer.getvalue()


@contextlib.contextmanager
def progress(total: int, description: str) -> Iterator[Callable[[int], None]]:
    """A progress bar on stderr while the block runs; yields `advance(count)`."""
    from rich.console import Console
    from rich.progress import Progress

    with Progress(console=Console(stderr=True), transient=True) as bar:
        task = bar.add_task(description, total=total)
        yield lambda count: bar.advance(task, count)
