"""JSON of `robodyn diff`: the contract's keys (changes, gravity, payload_capacity,
findings, units) and the rest of the comparison, SI values."""

from __future__ import annotations

import math
from typing import Any

from robodyn.changes.record import DiffResult
from robodyn.findings import Finding
from robodyn.render.json import JSONValue, dumps


def _finite(value: JSONValue) -> JSONValue:
    """`value` with every NaN or infinity, however deep, as None: JSON has no text for
    them (a massless robot's centre of mass, a singular mass matrix's condition)."""
    if isinstance(value, float) and not math.isfinite(value):
        return None
    if isinstance(value, list | tuple):
        return [_finite(v) for v in value]
    if isinstance(value, dict):
        return {k: _finite(v) for k, v in value.items()}
    return value


def _delta(old: float | None, new: float | None) -> float | None:
    """new − old, None where either is unknown."""
    if old is None or new is None:
        return None
    return new - old


def _vector_delta(old: list[float], new: list[float]) -> list[float]:
    """new − old per component."""
    return [n - o for o, n in zip(old, new, strict=True)]


def finding_data(f: Finding) -> dict[str, JSONValue]:
    """A finding as check's JSON gives it."""
    return {"path": f.path, "rule": f.rule, "severity": f.severity.label,
            "subject": f.subject, "message": f.message, "hint": f.hint, "line": f.line,
            "file": f.source, "line_kind": f.line_kind if f.line is not None else None}


def diff_data(result: DiffResult) -> dict[str, JSONValue]:
    """The JSON-ready dict of a diff (numbers JSON cannot write as null)."""
    gravity = result.gravity
    torque = ["N" if kind == "prismatic" else "N·m" for kind in result.kinds]
    position = ["m" if kind == "prismatic" else "rad" for kind in result.kinds]
    capacity = result.capacity
    data: dict[str, JSONValue] = {
        "command": "diff", "old": result.old, "new": result.new,
        "changes": [{"element": c.element, "kind": c.kind, "field": c.field,
                     "old": c.old, "new": c.new} for c in result.changes],
        "renamed": result.renamed,
        "joints": result.joint_names,
        "mass": {"old": result.mass[0], "new": result.mass[1],
                 "delta": result.mass[1] - result.mass[0]},
        "com": {"old": result.com[0], "new": result.com[1],
                "delta": _vector_delta(result.com[0], result.com[1])},
        "gravity": {"q": gravity["q"], "old": gravity["old"], "new": gravity["new"],
                    "delta": gravity["delta"],
                    "worst": [{"joint": w.joint, "delta": w.delta, "q": w.q,
                               "relative": w.relative} for w in gravity["worst"]]},
        "payload_capacity": _capacity(capacity),
        "condition": result.condition,
        "trajectory": result.trajectory,
        "findings": {"introduced": [finding_data(f) for f in result.introduced],
                     "resolved": [finding_data(f) for f in result.resolved]},
        "fail_on": result.fail_on,
        "exceeded": [{"quantity": q, "change": c, "limit": limit}
                     for q, c, limit in result.exceeded],
        "exit_code": result.exit_code(),
        "units": {"mass": "kg", "com": "m", "gravity": torque, "q": position,
                  "payload_capacity": "kg", "condition": "1",
                  "trajectory": {"peak_tau": torque, "rms_tau": torque,
                                 "peak_effort_ratio": "1"},
                  "exceeded": "%",
                  "changes": "SI: kg, m, rad, kg·m², N·m or N, m/s or rad/s"},
        "notes": result.notes,
    }
    return {key: _finite(value) for key, value in data.items()}


def render_diff_json(result: DiffResult) -> str:
    """A diff as JSON text."""
    return dumps(diff_data(result)) + "\n"


def _capacity(capacity: dict[str, Any]) -> dict[str, JSONValue]:
    """old, new, new − old and the frame; where the end effector is another link on the
    new side ("moved"), each side's frame too."""
    out: dict[str, JSONValue] = {"old": capacity["old"], "new": capacity["new"],
                                 "delta": _delta(capacity["old"], capacity["new"]),
                                 "frame": capacity["frame"]}
    if capacity.get("moved"):
        out.update(old_frame=capacity["old_frame"], new_frame=capacity["new_frame"])
    return out
