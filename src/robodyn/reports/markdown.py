"""A report as Markdown for a code host: pipe tables, plots as SVG files beside it.

The verdict is a GitHub alert (a quoted block elsewhere); every name from the URDF is
escaped, so it is text, never markup or HTML. Plots are written as SVG files into a
folder next to the page and linked relatively, so the page renders where it lies.
"""

from __future__ import annotations

import re

from robodyn.errors import inline
from robodyn.render.markdown import escaped
from robodyn.reports.blocks import (
    Block,
    Cell,
    Code,
    Document,
    Facts,
    Link,
    Paragraph,
    Plot,
    Section,
    Table,
)

ALERTS = {"errors": "CAUTION", "warnings": "WARNING", "pass": "TIP"}


def text(value: str) -> str:
    """Plain text safe in Markdown: markup characters escaped, no HTML, one line (a
    name's newlines, tabs and controls escaped, `errors.inline`; spaces collapsed)."""
    return escaped(" ".join(inline(value).split()))


def slug(title: str) -> str:
    """The anchor a code host gives a heading (GitHub's rule)."""
    kept = re.sub(r"[^\w\- ]", "", title.lower())
    return kept.replace(" ", "-")


def _cell(cell: Cell) -> str:
    if isinstance(cell, Link):
        return f"[{text(cell.text)}]({cell.href})"
    return text(cell) or " "


def _table(table: Table) -> list[str]:
    align = table.align or "l" * len(table.header)
    lines = []
    if table.caption:
        lines += [f"*{text(table.caption)}*", ""]
    lines.append("| " + " | ".join(text(h) or " " for h in table.header) + " |")
    lines.append("|" + "|".join(" ---: " if a == "r" else " --- " for a in align) + "|")
    lines += ["| " + " | ".join(_cell(c) for c in row) + " |" for row in table.rows]
    return lines


def _fence(code: str) -> str:
    longest = max((len(run) for run in re.findall(r"`+", code)), default=0)
    return "`" * max(3, longest + 1)


def _block(block: Block, folder: str | None, files: dict[str, str]) -> list[str]:
    if isinstance(block, Table):
        return _table(block)
    if isinstance(block, Paragraph):
        return [f"> {text(block.text)}" if block.kind else text(block.text)]
    if isinstance(block, Facts):
        return [f"- **{text(name)}**: {text(value)}" for name, value in block.items]
    if isinstance(block, Code):
        fence = _fence(block.text)
        return [f"{fence}console", f"$ {block.text}", fence]
    assert isinstance(block, Plot)
    if folder is None:
        return []
    name = f"{folder}/{block.key}.svg"
    files[name] = block.svg
    return [f"![{text(block.title)}]({name})", "", f"*{text(block.caption)}*"]


def _section(section: Section, folder: str | None, files: dict[str, str],
             level: str) -> list[str]:
    lines = [f"{level} {text(section.title)}"]
    for block in section.blocks:
        rendered = _block(block, folder, files)
        if rendered:
            lines += ["", *rendered]
    return lines


def render_markdown(document: Document, folder: str | None,
                    level: int = 1) -> tuple[str, dict[str, str]]:
    """The document as Markdown, and its plots (relative path → SVG text).

    Args:
        document: what to write.
        folder: the folder of the plots, relative to the page; None leaves them out.
        level: the heading level of the title (sections are one deeper).
    """
    files: dict[str, str] = {}
    verdict = document.verdict
    title, sub = "#" * level, "#" * (level + 1)
    lines = [f"{title} {text(document.title)}", "", f"`{document.subtitle}`"
             if "`" not in document.subtitle else text(document.subtitle), "",
             f"> [!{ALERTS[verdict.level]}]", f"> **{text(verdict.headline)}**", ">"]
    lines += [f"> - {text(reason)}" for reason in verdict.reasons]
    if verdict.evidence:
        lines += [">", *(f"> - {text(line)}" for line in verdict.evidence)]
    if level == 1:
        lines += ["", " · ".join(f"[{text(s.title)}](#{slug(s.title)})"
                                for s in document.sections)]
    for section in document.sections:
        lines += ["", *_section(section, folder, files, sub)]
    return "\n".join(lines) + "\n", files
