"""GitHub Actions workflow commands: one annotation per finding."""

from __future__ import annotations

from robodyn.checks.rules import RULES
from robodyn.findings import CheckReport, Severity

_COMMAND = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "notice"}


def _data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def _property(text: str) -> str:
    return _data(text).replace(":", "%3A").replace(",", "%2C")


def render_github(report: CheckReport, fail_on: str) -> str:
    """`::error file=…,line=…,title=…::message` lines, escaped as GitHub requires."""
    lines = []
    for f in report.findings:
        properties = [f"file={_property(f.source)}"]
        if f.source_line is not None:
            properties.append(f"line={f.source_line}")
        properties.append(f"title={_property(f'{f.rule} {RULES[f.rule].name}')}")
        message = f.message + (f" (hint: {f.hint})" if f.hint else "")
        if f.line is not None and f.source_line is None:
            message += f" ({f.where} of {f.path})"
        lines.append(f"::{_COMMAND[f.severity]} {','.join(properties)}::{_data(message)}")
    lines.append(f"robodyn check: {report.tally()}")
    return "\n".join(lines) + "\n"
