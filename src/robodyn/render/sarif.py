"""SARIF 2.1.0, the format of GitHub code scanning and other static-analysis viewers."""

from __future__ import annotations

from pathlib import Path

from robodyn import __version__
from robodyn.checks.rules import RULES
from robodyn.description.packages import real
from robodyn.findings import CheckReport, Severity
from robodyn.render.json import JSONValue, dumps

SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"
_LEVEL = {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "note"}


def _uri(path: str) -> str:
    """A relative URI where the file is below the working directory, else absolute."""
    resolved = real(path)  # a symlink loop (an S001 finding) is kept as it is
    try:
        return resolved.relative_to(Path.cwd()).as_posix()
    except ValueError:
        return resolved.as_uri()


def sarif_data(report: CheckReport) -> dict[str, JSONValue]:
    """The SARIF log as a dict: one run, every rule described, one result per finding."""
    codes = sorted(RULES)
    rules: list[JSONValue] = [{"id": code, "name": RULES[code].name,
                               "shortDescription": {"text": RULES[code].summary},
                               "properties": {"family": RULES[code].family},
                               "defaultConfiguration": {"level": _LEVEL[RULES[code].severity]}}
                              for code in codes]
    results: list[JSONValue] = []
    for f in report.findings:
        location: dict[str, JSONValue] = {"artifactLocation": {"uri": _uri(f.source)}}
        if f.source_line is not None:
            location["region"] = {"startLine": f.source_line}
        # the hint its own sentence: a message seldom ends with a full stop
        stop = "" if f.message.rstrip().endswith((".", "!", "?")) else "."
        text = f.message + (f"{stop} Hint: {f.hint}" if f.hint else "")
        if f.line is not None and f.source_line is None:
            text += f" ({f.where} of {f.path}.)"
        physical: dict[str, JSONValue] = {"physicalLocation": location}
        result: dict[str, JSONValue] = {"ruleId": f.rule, "ruleIndex": codes.index(f.rule),
                                        "level": _LEVEL[f.severity], "message": {"text": text},
                                        "locations": [physical]}
        if f.subject is not None:
            physical["logicalLocations"] = [{"name": f.subject}]
        if f.calls:
            result["relatedLocations"] = [
                {"id": i, "message": {"text": f"macro '{name}' called here"},
                 "physicalLocation": {"artifactLocation": {"uri": _uri(file)},
                                      "region": {"startLine": line}}}
                for i, (file, line, name) in enumerate(f.calls)]
        results.append(result)
    driver: dict[str, JSONValue] = {"name": "robodyn", "version": __version__, "rules": rules,
                                    "informationUri": "https://pypi.org/project/robodyn/"}
    return {"$schema": SCHEMA, "version": "2.1.0",
            "runs": [{"tool": {"driver": driver}, "results": results}]}


def render_sarif(report: CheckReport, fail_on: str) -> str:
    """A check report as SARIF 2.1.0 JSON text."""
    return dumps(sarif_data(report)) + "\n"
