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

import click

from robodyn.errors import one_line

SUFFIXES = {".json": "json", ".csv": "csv", ".md": "md", ".markdown": "md", ".txt": "table",
            ".html": "html", ".htm": "html", ".sarif": "sarif", ".xml": "junit"}


def warn(message: str) -> None:
    """A warning on stderr, one line."""
    click.echo(f"warning: {one_line(message)}", err=True)


def resolve_format(fmt: str | None, output: str | None, allowed: Iterable[str],
                   default: str) -> str:
    """The format to write: --format, else the one --output's suffix names, else default.

    Raises:
        click.UsageError: --format contradicts the suffix, or the suffix names a format
            the command cannot write.
    """
    allowed = tuple(allowed)
    implied = None
    if output and output != "-":
        implied = SUFFIXES.get(Path(output).suffix.lower())
    if fmt is None:
        if implied is not None and implied not in allowed:
            raise click.UsageError(f"--output {output}: this command writes "
                                   f"{', '.join(allowed)}, not {implied}")
        return implied or default
    if implied is not None and implied != fmt and not (fmt == "table" and implied == "text"):
        raise click.UsageError(f"--format {fmt} does not match --output {output} (a "
                               f"{implied} suffix)")
    return fmt


def emit(text: str, output: str | None, inputs: Iterable[str] = ()) -> None:
    """Text to stdout (`output` None or "-") or, atomically, to a file."""
    from robodyn.io.files import write_text

    if output and output != "-":
        write_text(output, text, inputs)
    else:
        click.echo(text, nl=False)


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
