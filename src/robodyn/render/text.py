"""Terminal output with rich: check's coloured findings, and a progress bar for long runs.

The only module that imports rich.
"""

from __future__ import annotations

import contextlib
import io
import sys
import threading
from collections.abc import Callable, Iterator
from typing import TYPE_CHECKING

from robodyn.checks.rules import RULES
from robodyn.findings import CheckReport

if TYPE_CHECKING:
    from rich.console import Console


def _console(file: io.StringIO) -> Console:
    """A console writing to `file`: the terminal's width and styles on a terminal; else
    plain text, never wrapped (paths and messages stay whole for grep and CI logs)."""
    from rich.console import Console

    terminal = sys.stdout.isatty()
    return Console(file=file, width=None if terminal else 10_000, force_terminal=terminal,
                   highlight=False, markup=False, soft_wrap=not terminal)


@contextlib.contextmanager
def delayed_progress(description: str, delay: float
                     ) -> Iterator[Callable[[int, int], None]]:
    """A progress line on stderr that appears once the block has run `delay` seconds (a
    shorter block shows none) and refreshes itself while the block runs; yields
    `update(done, total)`. It is gone when the block ends."""
    from rich.console import Console
    from rich.progress import Progress

    bar = Progress(console=Console(stderr=True), transient=True)
    task = bar.add_task(description, total=None)
    lock, state = threading.Lock(), {"ended": False, "shown": False}

    def show() -> None:
        with lock:
            if not state["ended"]:
                bar.start()
                state["shown"] = True

    timer = threading.Timer(delay, show)
    timer.daemon = True
    timer.start()
    try:
        yield lambda done, total: bar.update(task, completed=done, total=total)
    finally:
        timer.cancel()
        with lock:
            state["ended"] = True
            if state["shown"]:
                bar.stop()


_STYLE = {"error": "bold red", "warning": "yellow", "info": "cyan"}


def render_check_text(report: CheckReport, fail_on: str) -> str:
    """Findings grouped by file, with line, rule, severity, message and hint; a summary."""
    from rich.text import Text

    buffer = io.StringIO()
    console = _console(buffer)
    for path, findings in report.by_file().items():
        console.print(Text(path, style="bold underline"))
        if not findings:
            console.print(Text("  no findings", style="green"))
        for f in findings:
            line = Text("  ")
            line.append(f"{f.where}:", style="dim")
            line.append(f" {f.rule} ", style="bold")
            line.append(f.severity.label, style=_STYLE[f.severity.label])
            line.append(f" {RULES[f.rule].name}: {f.message}")
            console.print(line)
            if f.hint:
                console.print(Text(f"      hint: {f.hint}", style="dim"))
    console.print(Text(f"checked {report.tally()}; fail on {fail_on}: exit "
                       f"{report.exit_code(fail_on)}", style="bold"))
    if report.config:
        console.print(Text(f"config: {report.config}", style="dim"))
    return buffer.getvalue()
