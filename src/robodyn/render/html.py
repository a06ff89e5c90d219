"""A standalone HTML summary of a check; every piece of text from a file is escaped."""

from __future__ import annotations

from html import escape

from robodyn.checks.rules import RULES
from robodyn.findings import CheckReport

_STYLE = """body{font-family:system-ui,sans-serif;margin:2em;color:#222}
table{border-collapse:collapse;margin:1em 0}td,th{border:1px solid #ccc;padding:.3em .6em;
text-align:left;vertical-align:top}.error{color:#b00020}.warning{color:#8a6100}
.info{color:#245}.clean{color:#176b2c}code{font-size:95%}"""


def _worst(counts: dict[str, int]) -> str:
    return next((label for label in ("error", "warning") if counts[label]), "clean")


def render_check_html(report: CheckReport, fail_on: str) -> str:
    """The report as one HTML page: summary, then a table of findings per file."""
    counts = report.counts()
    parts = ["<!DOCTYPE html>", '<html lang="en"><head><meta charset="utf-8">',
             "<title>robodyn check</title>", f"<style>{_STYLE}</style></head><body>",
             "<h1>robodyn check</h1>",
             f'<p id="summary" class="{_worst(counts)}">{escape(report.tally())} '
             f"(fail on {escape(fail_on)}: exit {report.exit_code(fail_on)})</p>"]
    for path, findings in report.by_file().items():
        parts.append(f"<h2><code>{escape(path)}</code></h2>")
        if not findings:
            parts.append('<p class="clean">No findings.</p>')
            continue
        parts.append("<table><tr><th>line</th><th>rule</th><th>severity</th>"
                     "<th>subject</th><th>message</th><th>hint</th></tr>")
        for f in findings:
            parts.append(
                f'<tr class="{f.severity.label}"><td>{escape(f.where) if f.line else ""}</td>'
                f"<td>{escape(f.rule)} {escape(RULES[f.rule].name)}</td>"
                f"<td>{f.severity.label}</td><td>{escape(f.subject or '')}</td>"
                f"<td>{escape(f.message)}</td><td>{escape(f.hint)}</td></tr>")
        parts.append("</table>")
    parts.append("</body></html>")
    return "\n".join(parts) + "\n"
