"""JSON output of a calculation: the contract's shape, SI values, units per joint."""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from typing import TYPE_CHECKING, TypeAlias

import numpy as np

if TYPE_CHECKING:
    from robodyn.findings import CheckReport
    from robodyn.results import Result

#: What JSON text holds: null, true/false, numbers, strings, arrays and objects of them
#: (read-only views, so a list[float] or a dict[str, str] is one).
JSONValue: TypeAlias = (bool | int | float | str | Sequence["JSONValue"]
                        | Mapping[str, "JSONValue"] | None)


def _number(value: float, integer: bool = False) -> float | int | None:
    if not math.isfinite(value):
        return None
    return int(value) if integer else float(value)


def result_data(result: Result) -> dict[str, JSONValue]:
    """The JSON-ready dict of a result: command, robot, joints, each column, units, info."""
    data: dict[str, JSONValue] = {"command": result.command, "robot": result.robot,
                                  "joints": result.joints}
    flat = result.columns + [c for g in result.groups if not g.nested for c in g.columns]
    for col in flat:
        data[col.key] = (list(col.text) if col.text is not None
                         else [_number(v, col.integer) for v in col.values])
    units: dict[str, JSONValue] = {col.key: col.units for col in flat if col.text is None}
    data["units"] = units
    for group in result.groups:
        if group.nested:
            data[group.key] = [{col.key: _number(col.values[i], col.integer)
                                for col in group.columns}
                               for i in range(len(result.joints))]
            units[group.key] = {col.key: col.units for col in group.columns}
    for key, (_, matrix) in result.matrices.items():
        data[key] = np.asarray(matrix).tolist()
    clash = set(data) & (set(result.info) | {"inputs", "warnings", "notes"})
    if clash:
        raise ValueError(f"result facts {sorted(clash)} would overwrite columns")
    data.update(result.info)
    data["inputs"] = result.inputs
    data["warnings"] = result.warnings
    data["notes"] = result.notes
    return data


def dumps(value: JSONValue, indent: str = "") -> str:
    """JSON text, indented, with lists of plain values kept on one line; every key and
    leaf is written by `json` (keys ASCII-escaped, values as UTF-8 text)."""
    inner = indent + "  "
    if isinstance(value, dict) and value:
        items = [f"{inner}{_key(k)}: {dumps(v, inner)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + f"\n{indent}}}"
    if isinstance(value, list) and any(isinstance(v, dict | list) for v in value):
        return "[\n" + ",\n".join(inner + dumps(v, inner) for v in value) + f"\n{indent}]"
    return json.dumps(value, ensure_ascii=False)


def _key(key: object) -> str:
    """A key of an indented object, exactly as `json.dumps({key: 0})` writes it (1 as "1",
    None as "null"; a TypeError for keys JSON has no text for)."""
    return json.dumps({key: 0})[1:-4]


def render_json(result: Result) -> str:
    """The result as JSON text."""
    return dumps(result_data(result)) + "\n"


def check_data(report: CheckReport, fail_on: str) -> dict[str, JSONValue]:
    """The contract's shape: findings (path, rule, severity, subject, message, hint, line),
    and where the line is: `file` (the file it is in), `line_kind` ("urdf",
    "xacro-source", "xacro-expansion") and, for xacro sources, the macro `calls`."""
    findings: list[JSONValue] = [
        {"path": f.path, "rule": f.rule, "severity": f.severity.label, "subject": f.subject,
         "message": f.message, "hint": f.hint, "line": f.line, "file": f.source,
         "line_kind": f.line_kind if f.line is not None else None,
         "calls": [{"file": file, "line": line, "macro": name}
                   for file, line, name in f.calls]}
        for f in report.findings]
    return {"findings": findings,
            "summary": {**report.summary(), "fail_on": fail_on,
                        "exit_code": report.exit_code(fail_on)}}


def render_check_json(report: CheckReport, fail_on: str) -> str:
    """A check report as JSON text."""
    return dumps(check_data(report, fail_on)) + "\n"
