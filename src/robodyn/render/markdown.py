"""Markdown output of a calculation: a pipe table with units in the headings."""

from __future__ import annotations

import re
from collections.abc import Callable

from robodyn.render.layout import cells, footer, headings, matrix_rows
from robodyn.results import Result

_MARKUP = re.compile(r"([\\`*\[\]|~])")  # emphasis, code, links, tables, strike-through
_LONE_UNDERSCORE = re.compile(r"(?<![A-Za-z0-9])_|_(?![A-Za-z0-9])")  # emphasis by _


def _escape(text: str) -> str:
    """Text safe in Markdown: no HTML tags or entities."""
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def _cell(text: str) -> str:
    """A table cell of robodyn's own text: no HTML, no stray table pipes."""
    return _escape(text).replace("|", "\\|")


def escaped(text: str) -> str:
    """A name from the file (a joint, a link, the robot) as Markdown text: no HTML, no
    markup (`*`, `_` at a word's edge, backticks, brackets, pipes), so `*wrist*` stays the
    name. The reports' Markdown escapes its texts with it too."""
    html = text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")
    return _LONE_UNDERSCORE.sub(r"\\_", _MARKUP.sub(r"\\\1", html))


def _row(items: list[str], escape: Callable[[str], str] = _cell) -> str:
    return "| " + " | ".join(escape(item) for item in items) + " |"


def render_markdown(result: Result) -> str:
    """The result as a Markdown section: heading, table, facts, notes, matrices."""
    titles = headings(result)
    lines = [f"### robodyn {result.command}: {escaped(result.robot)}", "", _row(titles),
             "|" + "|".join([" --- "] + [" ---: "] * (len(titles) - 1)) + "|"]
    lines += [_row(row, escaped) for row in cells(result)]
    for group in result.groups:
        titles = headings(result, group.columns)
        lines += ["", f"**{_escape(group.title)}**", "", _row(titles),
                  "|" + "|".join([" --- "] + [" ---: "] * (len(titles) - 1)) + "|"]
        lines += [_row(row, escaped) for row in cells(result, group.columns)]
    for _, (title, matrix) in result.matrices.items():
        lines += ["", f"**{title}**", ""]
        size = len(matrix)
        lines += [_row(["", *result.joints[:size]], escaped),
                  "|" + "|".join([" --- "] + [" ---: "] * size) + "|"]
        lines += [_row(row, escaped) for row in matrix_rows(result.joints[:size], matrix)]
    extra = [f"warning: {w}" for w in result.warnings] + footer(result)
    if extra:
        lines.append("")
        lines += [f"- {_escape(line)}" for line in extra]
    return "\n".join(lines) + "\n"
