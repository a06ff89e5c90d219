"""Where a command's output goes: stdout or a file, in the format asked or implied.

Data goes to stdout, messages to stderr. `--output FILE` writes atomically, never over
one of the command's inputs; its suffix sets the format unless `--format` is given, and
a format that contradicts the suffix is a usage error; `-o -` is stdout.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

import click

from robodyn.errors import MAX_LINE, InputError, one_line
from robodyn.files import check_output, write_text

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
    if not output or output == "-":
        return
    suffix = Path(output).suffix.lower()
    if suffix in SUFFIXES and suffix != ".csv":
        raise InputError(f"{output}: a run is written as CSV or Parquet (.csv, .parquet); "
                         "--output is the run, not its summary",
                         f"write the summary with {summary} {output}")


def emit(text: str, output: str | None, inputs: Iterable[str] = ()) -> None:
    """Text to stdout (`output` None or "-") or, atomically, to a file."""
    if output and output != "-":
        write_text(output, text, inputs)
    else:
        click.echo(text, nl=False)


def check_summary(output: OutputOptions, files: list[str], formats: Iterable[str]) -> None:
    """Refuse --summary (its format, its path) before the run is computed and written."""
    if output.summary not in (None, "-"):
        check_output(output.summary, files)  # an input: the first thing to say
    resolve_format(output.fmt, output.summary, formats, "table", "--summary")
    check_run_output(output.output)
    if output.output == "-" and output.summary == "-":
        raise click.UsageError("--output - and --summary - both write to stdout, where the "
                               "run's rows and the summary could not be told apart; give "
                               "one of them a file (with --output - alone the summary goes "
                               "to stderr)")
    check_distinct({"--output": output.output, "--summary": output.summary})


def check_distinct(outputs: dict[str, str | None]) -> None:
    """Refuse two of a command's outputs (option -> path; None or "-": none) that name one
    file, by resolved path or by device and inode (a hard link, a symlink), before any
    work: the second write would destroy the first.

    Raises:
        click.UsageError: two options name the same file (exit 2).
    """
    named = [(option, path) for option, path in outputs.items() if path not in (None, "-")]
    for i, (first, a) in enumerate(named):
        for second, b in named[i + 1:]:
            if same_path(str(a), str(b)):
                raise click.UsageError(f"{first} {a} and {second} {b} name the same file; "
                                       "give each output its own path")


def check_suffix(option: str, path: str | None, suffixes: tuple[str, ...], what: str) -> None:
    """Refuse an output file whose suffix is not one of `suffixes` (".urdf", ".xml").

    Raises:
        click.UsageError: `path` ends otherwise (exit 2): robodyn would write `what` into
            a file its name says is something else.
    """
    if path in (None, "-") or Path(str(path)).suffix.lower() in suffixes:
        return
    raise click.UsageError(f"{option} {path}: {what} is written to a "
                           f"{' or '.join(suffixes)} file")


def same_path(a: str, b: str) -> bool:
    """Whether two paths name one file: the same resolved path, or the same inode."""
    if os.path.realpath(a) == os.path.realpath(b):
        return True
    try:
        return os.path.samefile(a, b)
    except (OSError, ValueError):
        return False


def tell(notes: Iterable[str]) -> None:
    """Notes of loading and modelling, as warnings on stderr."""
    for note in notes:
        warn(note)
