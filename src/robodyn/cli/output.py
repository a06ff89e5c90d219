"""Where a command's output goes: stdout or a file, in the format asked or implied.

Data goes to stdout, messages to stderr. `--output FILE` writes atomically, never over
one of the command's inputs; its suffix sets the format unless `--format` is given, and
a format that contradicts the suffix is a usage error; `-o -` is stdout.
"""

from __future__ import annotations

import contextlib
import sys
from collections.abc import Callable, Iterable, Iterator
from pathlib import Path
from typing import TYPE_CHECKING

import click

from robodyn.errors import MAX_LINE, one_line

if TYPE_CHECKING:
    from robodyn.calc.options import OutputOptions

SUFFIXES = {".json": "json", ".csv": "csv", ".md": "md", ".markdown": "md", ".txt": "table",
            ".html": "html", ".htm": "html", ".sarif": "sarif", ".xml": "junit"}


def warn(message: str) -> None:
    """A warning on stderr, one line."""
    click.echo(f"warning: {one_line(message, MAX_LINE)}", err=True)


def resolve_format(fmt: str | None, output: str | None, allowed: Iterable[str],
                   default: str, option: str = "--output") -> str:
    """The format to write: --format, else the one --output's suffix names, else default
    (a name without a suffix).

    Raises:
        click.UsageError: --format contradicts the suffix, the suffix names a format the
            command cannot write, or (without --format) a suffix robodyn writes no
            format for (`-o x.xlsx` must not get a box-drawing table).
    """
    allowed = tuple(allowed)
    implied = None
    suffix = Path(output).suffix.lower() if output and output != "-" else ""
    if suffix:
        implied = SUFFIXES.get(suffix)
        if implied == "table" and "table" not in allowed and "text" in allowed:
            implied = "text"  # .txt: check's text
    if fmt is None:
        if implied is None and suffix:
            raise click.UsageError(f"{option} {output}: robodyn writes no '{suffix}' files; "
                                   f"this command writes {suffixes_of(allowed)}")
        if implied is not None and implied not in allowed:
            raise click.UsageError(f"{option} {output}: this command writes "
                                   f"{', '.join(allowed)}, not {implied}")
        return implied or default
    if implied is not None and implied != fmt:
        raise click.UsageError(f"--format {fmt} does not match {option} {output} (a "
                               f"{implied} suffix)")
    return fmt


def suffixes_of(formats: Iterable[str]) -> str:
    """'table (.txt), json (.json)…': each format with the suffixes that name it."""
    parts = []
    for fmt in formats:
        found = [s for s, f in SUFFIXES.items() if f == ("table" if fmt == "text" else fmt)]
        parts.append(f"{fmt} ({', '.join(found)})" if found else fmt)
    return ", ".join(parts)


def check_run_output(output: str | None, summary: str = "--summary") -> None:
    """Refuse `-o` of a run (τ(t), a simulated run) named like a summary: it is .csv or
    .parquet, and the summary has its own option.

    Raises:
        InputError: -o names a .json, .md, .txt… file (exit 3, as any run file robodyn
            cannot write).
    """
    from robodyn.errors import InputError

    if not output or output == "-":
        return
    suffix = Path(output).suffix.lower()
    if suffix in SUFFIXES and suffix != ".csv":
        raise InputError(f"{output}: a run is written as CSV or Parquet (.csv, .parquet); "
                         "--output is the run, not its summary",
                         f"write the summary with {summary} {output}")


def emit(text: str, output: str | None, inputs: Iterable[str] = ()) -> None:
    """Text to stdout (`output` None or "-") or, atomically, to a file."""
    from robodyn.files import write_text

    if output and output != "-":
        write_text(output, text, inputs)
    else:
        click.echo(text, nl=False)


def check_summary(output: OutputOptions, files: list[str], formats: Iterable[str]) -> None:
    """Refuse --summary (its format, its path) before the run is computed and written."""
    from robodyn.files import check_output

    if output.summary not in (None, "-"):
        check_output(output.summary, files)  # an input: the first thing to say
    resolve_format(output.fmt, output.summary, formats, "table", "--summary")
    check_run_output(output.output)
    named = [path for path in (output.summary, output.output) if path not in (None, "-")]
    if len(named) == 2 and _same_path(*named):
        raise click.UsageError("--summary and --output name the same file")


def _same_path(a: str, b: str) -> bool:
    import os

    return os.path.realpath(a) == os.path.realpath(b)


def tell(notes: Iterable[str]) -> None:
    """Notes of loading and modelling, as warnings on stderr."""
    for note in notes:
        warn(note)


@contextlib.contextmanager
def progress_bar(description: str, minimum: int = 50_000
                 ) -> Iterator[Callable[[int, int], None] | None]:
    """A callback `(done, total)` drawing a progress bar on a terminal's stderr for runs of
    at least `minimum` items; None when stderr is not a terminal."""
    if not sys.stderr.isatty():
        yield None
        return
    from robodyn.render.text import progress

    with contextlib.ExitStack() as stack:
        state: dict[str, Callable[[int], None]] = {}

        def update(done: int, total: int) -> None:
            if total < minimum:
                return
            if "advance" not in state:
                state["advance"] = stack.enter_context(progress(total, description))
                state["done"] = 0  # type: ignore[assignment]
            state["advance"](done - state["done"])  # type: ignore[operator]
            state["done"] = done  # type: ignore[assignment]

        yield update
