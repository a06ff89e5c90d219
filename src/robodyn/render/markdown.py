"""Markdown output of a calculation: a pipe table with units in the headings."""

from __future__ import annotations

from robodyn.checks.rules import RULES
from robodyn.findings import CheckReport
from robodyn.render.layout import cells, footer, headings, matrix_rows
from robodyn.results import Result


def _escape(text: str) -> str:
    """Text safe in Markdown: no HTML tags or entities, no stray table pipes."""
    return text.replace("&", "&amp;").replace("<", "&lt;").replace(">", "&gt;")


def _row(items: list[str]) -> str:
    return "| " + " | ".join(_escape(item).replace("|", "\\|") for item in items) + " |"


def render_markdown(result: Result) -> str:
    """The result as a Markdown section: heading, table, facts, notes, matrices."""
    titles = headings(result)
    lines = [f"### robodyn {result.command}: {_escape(result.robot)}", "", _row(titles),
             "|" + "|".join([" --- "] + [" ---: "] * (len(titles) - 1)) + "|"]
    lines += [_row(row) for row in cells(result)]
    for group in result.groups:
        titles = headings(result, group.columns)
        lines += ["", f"**{_escape(group.title)}**", "", _row(titles),
                  "|" + "|".join([" --- "] + [" ---: "] * (len(titles) - 1)) + "|"]
        lines += [_row(row) for row in cells(result, group.columns)]
    for _, (title, matrix) in result.matrices.items():
        lines += ["", f"**{title}**", ""]
        size = len(matrix)
        lines += [_row(["", *result.joints[:size]]),
                  "|" + "|".join([" --- "] + [" ---: "] * size) + "|"]
        lines += [_row(row) for row in matrix_rows(result.joints[:size], matrix)]
    extra = [f"warning: {w}" for w in result.warnings] + footer(result)
    if extra:
        lines.append("")
        lines += [f"- {_escape(line)}" for line in extra]
    return "\n".join(lines) + "\n"


def render_check_markdown(report: CheckReport, fail_on: str) -> str:
    """A check report as Markdown: a summary line, then a table of findings per file."""
    lines = ["## robodyn check", "",
             f"{report.tally()} (fail on {fail_on}: exit {report.exit_code(fail_on)})"]
    if report.config:
        lines += ["", f"config: `{_escape(report.config)}`"]
    for path, findings in report.by_file().items():
        lines += ["", f"### `{_escape(path)}`", ""]
        if not findings:
            lines.append("No findings.")
            continue
        lines += [_row(["line", "rule", "severity", "subject", "message"]),
                  "| ---: | --- | --- | --- | --- |"]
        lines += [_row([f.where if f.line is not None else "", f"{f.rule} {RULES[f.rule].name}",
                        f.severity.label, f.subject or "",
                        f.message + (f" — {f.hint}" if f.hint else "")])
                  for f in findings]
    return "\n".join(lines) + "\n"
