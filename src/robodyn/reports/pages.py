"""Writing reports: a page per robot, its plots beside it, an index for several robots.

HTML is one self-contained file per page. Markdown pages have their plots as SVG files
in a folder named after the page (`ir6.md` → `ir6-plots/`); stale SVGs in that folder
are removed. Every file is written atomically (`files`), the plots before the page
that links them, and never over an input.
"""

from __future__ import annotations

import re
from collections.abc import Iterable
from pathlib import Path
from typing import TYPE_CHECKING

from robodyn.errors import InputError, visible
from robodyn.files import check_output, is_input, write_text
from robodyn.reports.document import build_document, build_index
from robodyn.reports.html import render_html
from robodyn.reports.markdown import render_markdown, slug

if TYPE_CHECKING:
    from robodyn.reports.record import RobotReport

FORMATS = {".html": "html", ".htm": "html", ".md": "md", ".markdown": "md"}


def format_of(output: str) -> str:
    """"html" or "md" from a report file's suffix.

    Raises:
        InputError: another suffix.
    """
    fmt = FORMATS.get(Path(output).suffix.lower())
    if fmt is None:
        raise InputError(f"{output}: a report is .html or .md",
                         "name the output FILE.html or FILE.md")
    return fmt


def safe_stem(name: str) -> str:
    """A file-name stem of letters, digits, '.', '_' and '-' only."""
    stem = re.sub(r"[^A-Za-z0-9._-]+", "_", name).strip("._") or "robot"
    return stem[:80]


def page_files(report: RobotReport, page: str, fmt: str) -> dict[str, str]:
    """The files of one robot's page (relative path → text), the page itself last."""
    document = build_document(report)
    if fmt == "html":
        return {page: render_html([document])}
    text, plots = render_markdown(document, f"{safe_stem(Path(page).stem)}-plots")
    return {**plots, page: text}


def write_report(report: RobotReport, output: str, inputs: Iterable[str] = ()) -> None:
    """Write one robot's report to `output` (.html, or .md with its plot folder)."""
    target = Path(output)
    write_files(target.parent, page_files(report, target.name, format_of(output)), inputs)


def write_files(folder: Path, files: dict[str, str], inputs: Iterable[str] = ()) -> None:
    """Write `files` (relative path → text) into `folder`, atomically, in order; remove
    the SVGs of their plot folders that are no longer part of a page."""
    inputs = list(inputs)
    for relative in files:  # every target refused or not before anything is written
        if (folder / relative).parent.is_dir():
            check_output(folder / relative, inputs)
    plot_folders: dict[Path, set[str]] = {}
    for relative in files:
        if "/" in relative:
            sub, name = relative.split("/", 1)
            plot_folders.setdefault(folder / sub, set()).add(name)
    for path in plot_folders:
        try:
            path.mkdir(exist_ok=True)
        except OSError as exc:
            raise InputError(f"{path}: cannot make the folder for the plots: "
                             f"{exc.strerror}") from exc
    for relative, content in files.items():
        write_text(folder / relative, visible(content), inputs)
    for path, names in plot_folders.items():
        for stale in sorted(path.glob("*.svg")):
            if stale.name not in names and is_input(stale, inputs) is None:
                stale.unlink()


def check_pages(reports: list[RobotReport], output: str | None, fmt: str, command: str,
                fail_on: str, exit_code: int, inputs: Iterable[str] = ()) -> str | None:
    """`check --format html|md`: the text for stdout, or None when written to `output`.

    One robot: its report. Several: an index linking one page per robot, written beside
    the index (`-o out/index.html` → `out/ir6.html`, …); on stdout, one HTML page with
    every report after the index, or Markdown without plots.
    """
    if len(reports) == 1 and output not in (None, "-"):
        assert output is not None
        write_report(reports[0], output, inputs)
        return None
    if output in (None, "-"):
        return visible(_one_stream(reports, fmt, command, fail_on, exit_code))
    assert output is not None
    target = Path(output)
    names = _page_names(reports, target.name, fmt)
    index = build_index(reports, names, command, fail_on, exit_code)
    files: dict[str, str] = {}
    for report, name in zip(reports, names, strict=True):
        files.update(page_files(report, name, fmt))
    files[target.name] = (render_html([index]) if fmt == "html"
                          else render_markdown(index, None)[0])
    for name in names:
        _refuse_foreign(target.parent / name, output)
    write_files(target.parent, files, inputs)
    return None


_MARKS = (b"<title>robodyn report: ", b"# robodyn report: ")


def _refuse_foreign(path: Path, output: str) -> None:
    """A page written beside the index never replaces a file robodyn did not write
    (the index itself, named by -o, is the user's choice)."""
    try:
        with open(path, "rb") as existing:
            head = existing.read(4096)
    except FileNotFoundError:
        return
    except OSError as exc:
        raise InputError(f"{path}: cannot be written beside {output}: {exc.strerror}") from exc
    if not any(mark in head for mark in _MARKS):
        raise InputError(f"{path} exists and is not a robodyn report: the page of that "
                         f"robot, written beside {output}, would replace it",
                         "give -o a file in a folder of its own")


def refuse_foreign_pages(paths: list[str], output: str | None, fmt: str) -> None:
    """Before any work: the pages `check_pages` will write beside the index `output` for
    the robot files `paths` replace no file robodyn did not write (InputError)."""
    if len(paths) < 2 or output in (None, "-"):
        return
    assert output is not None
    target = Path(output)
    for name in page_names(paths, target.name, fmt):
        _refuse_foreign(target.parent / name, output)


def _page_names(reports: list[RobotReport], index: str, fmt: str) -> list[str]:
    """A page name per robot, from its file's name, unique beside the index."""
    return page_names([report.result.path for report in reports], index, fmt)


def page_names(paths: list[str], index: str, fmt: str) -> list[str]:
    """A page name per robot file, from its name, unique beside the index."""
    taken = {index.lower()}
    names = []
    for path in paths:
        stem = safe_stem(Path(path).stem)
        name, number = f"{stem}.{fmt}", 2
        while name.lower() in taken:
            name, number = f"{stem}-{number}.{fmt}", number + 1
        taken.add(name.lower())
        names.append(name)
    return names


def _one_stream(reports: list[RobotReport], fmt: str, command: str, fail_on: str,
                exit_code: int) -> str:
    """Everything in one text for stdout."""
    if len(reports) == 1:
        document = build_document(reports[0], plots=fmt == "html")
        return (render_html([document]) if fmt == "html"
                else render_markdown(document, None)[0])
    documents = [build_document(report, plots=fmt == "html") for report in reports]
    if fmt == "html":
        prefixes = [f"robot{i + 1}-" for i in range(len(reports))]
        index = build_index(reports, [f"#{p[:-1]}" for p in prefixes], command, fail_on,
                            exit_code)
        return render_html([index, *documents], ["", *prefixes])
    index = build_index(reports, [f"#{slug(d.title)}" for d in documents], command, fail_on,
                        exit_code)
    parts = [render_markdown(index, None)[0]]
    parts += [render_markdown(d, None, level=2)[0] for d in documents]
    return "\n---\n\n".join(parts)
