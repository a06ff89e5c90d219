"""JSON output of a calculation: the contract's shape, SI values, units per joint."""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from robodyn.findings import CheckReport
    from robodyn.results import Result


def _number(value: float) -> float | None:
    return float(value) if math.isfinite(value) else None


def result_data(result: Result) -> dict[str, Any]:
    """The JSON-ready dict of a result: command, robot, joints, each column, units, info."""
    data: dict[str, Any] = {"command": result.command, "robot": result.robot,
                            "joints": result.joints}
    flat = result.columns + [c for g in result.groups if not g.nested for c in g.columns]
    for col in flat:
        data[col.key] = (list(col.text) if col.text is not None
                         else [_number(v) for v in col.values])
    data["units"] = {col.key: col.units for col in flat if col.text is None}
    for group in result.groups:
        if group.nested:
            data[group.key] = [{col.key: _number(col.values[i]) for col in group.columns}
                               for i in range(len(result.joints))]
            data["units"][group.key] = {col.key: col.units for col in group.columns}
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


def dumps(value: Any, indent: str = "") -> str:
    """JSON text, indented, with lists of plain values kept on one line."""
    inner = indent + "  "
    if isinstance(value, dict) and value:
        items = [f"{inner}{_key(k)}: {dumps(v, inner)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + f"\n{indent}}}"
    if isinstance(value, list) and any(isinstance(v, dict | list) for v in value):
        return "[\n" + ",\n".join(inner + dumps(v, inner) for v in value) + f"\n{indent}]"
    return _compact(value)


# The text `json.dumps` writes, without importing `json` (its four modules cost a
# one-off calculation ~1 ms of its start-up): the same escapes, `repr` of floats, and
# "NaN"/"Infinity" for what it would write so. tests/render/test_json.py compares them.
_ESCAPES = {**{code: f"\\u{code:04x}" for code in range(0x20)},
            ord('"'): '\\"', ord("\\"): "\\\\", ord("\n"): "\\n", ord("\r"): "\\r",
            ord("\t"): "\\t", ord("\b"): "\\b", ord("\f"): "\\f"}


def _string(text: str, ascii_only: bool = False) -> str:
    """A JSON string (`ensure_ascii` as `ascii_only`)."""
    escaped = text.translate(_ESCAPES)
    if ascii_only and (not escaped.isascii() or "\x7f" in escaped):
        escaped = "".join(_ascii(char) for char in escaped)
    return f'"{escaped}"'


def _ascii(char: str) -> str:
    code = ord(char)
    if code < 0x7F:
        return char
    if code < 0x10000:
        return f"\\u{code:04x}"
    code -= 0x10000  # a UTF-16 surrogate pair
    return f"\\u{0xD800 | code >> 10:04x}\\u{0xDC00 | code & 0x3FF:04x}"


def _key(key: Any) -> str:
    """A key of an indented object, as `json.dumps({key: …})` writes it (ASCII)."""
    return _string(_key_text(key), ascii_only=True)


def _key_text(key: Any) -> str:
    """The text of a key of a one-line object, converted as `json.dumps` converts it."""
    if isinstance(key, str):
        return key
    if key is None or isinstance(key, bool | int | float):
        return _compact(key)
    raise TypeError(f"keys must be str, int, float, bool or None, not {type(key).__name__}")


def _compact(value: Any) -> str:
    """`json.dumps(value, ensure_ascii=False)`: one line, ", " and ": " between items."""
    if isinstance(value, str):
        return _string(value)
    if value is None:
        return "null"
    if value is True:
        return "true"
    if value is False:
        return "false"
    if isinstance(value, int):
        return int.__repr__(value)
    if isinstance(value, float):
        if math.isfinite(value):
            return float.__repr__(value)
        return "NaN" if value != value else "Infinity" if value > 0 else "-Infinity"
    if isinstance(value, list | tuple):
        return "[" + ", ".join(_compact(item) for item in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{_string(_key_text(k))}: {_compact(v)}"
                               for k, v in value.items()) + "}"
    raise TypeError(f"Object of type {type(value).__name__} is not JSON serializable")


def render_json(result: Result) -> str:
    """The result as JSON text."""
    return dumps(result_data(result)) + "\n"


def check_data(report: CheckReport, fail_on: str) -> dict[str, Any]:
    """The contract's shape: findings (path, rule, severity, subject, message, hint, line),
    and where the line is: `file` (the file it is in), `line_kind` ("urdf",
    "xacro-source", "xacro-expansion") and, for xacro sources, the macro `calls`."""
    findings = [{"path": f.path, "rule": f.rule, "severity": f.severity.label,
                 "subject": f.subject, "message": f.message, "hint": f.hint, "line": f.line,
                 "file": f.source, "line_kind": f.line_kind if f.line is not None else None,
                 "calls": [{"file": file, "line": line, "macro": name}
                           for file, line, name in f.calls]}
                for f in report.findings]
    return {"findings": findings,
            "summary": {**report.summary(), "fail_on": fail_on,
                        "exit_code": report.exit_code(fail_on)}}


def render_check_json(report: CheckReport, fail_on: str) -> str:
    """A check report as JSON text."""
    return dumps(check_data(report, fail_on)) + "\n"
