"""What the table and Markdown renderings of `robodyn diff` share: rows of words."""

from __future__ import annotations

import math
from collections.abc import Sequence

import numpy as np

from robodyn.changes.record import DiffResult
from robodyn.checks.capacity import pose_words
from robodyn.render.json import JSONValue

_UNITS = {"mass": "kg", "com": "m", "inertia": "kg·m²", "principal_moments": "kg·m²",
          "origin": "m, rad", "lower": "", "upper": "", "effort": "", "velocity": "",
          "damping": "", "friction": ""}


DIGITS = 4  # significant digits of a value in a table
MOST_DIGITS = 17  # enough for any double to print as itself


def number(value: JSONValue, digits: int = DIGITS) -> str:
    """A value in few characters: `digits` significant digits, lists and maps compacted."""
    if value is None:
        return "–"
    if isinstance(value, (bool, str)):
        return str(value)
    if isinstance(value, float) and math.isnan(value):
        return "–"  # none: a massless robot's centre of mass
    if isinstance(value, float) and math.isinf(value):
        return "∞" if value > 0 else "-∞"  # a singular mass matrix's condition
    if isinstance(value, int | float):
        return "0" if value == 0 else f"{value:.{digits}g}"
    if isinstance(value, dict):
        return ", ".join(f"{k} {number(v, digits)}" for k, v in value.items())
    if isinstance(value, list | tuple):
        return "(" + ", ".join(number(v, digits) for v in value) + ")" if not value or not \
            isinstance(value[0], str) else "; ".join(value)
    return str(value)


def distinct(old: JSONValue, new: JSONValue) -> tuple[str, str]:
    """An old and a new value as words, with as few significant digits (DIGITS at least)
    as tell them apart: a change is never printed as the same value twice. Lists and maps
    go element by element (an unchanged element keeps DIGITS), and equal values print
    with DIGITS (never as 16.822132000000003)."""
    if isinstance(old, list | tuple) and isinstance(new, list | tuple) and \
            len(old) == len(new) and old and not isinstance(old[0], str):
        pairs = [distinct(a, b) for a, b in zip(old, new, strict=True)]
        return ("(" + ", ".join(a for a, _ in pairs) + ")",
                "(" + ", ".join(b for _, b in pairs) + ")")
    if isinstance(old, dict) and isinstance(new, dict) and list(old) == list(new):
        pairs = [distinct(old[k], new[k]) for k in old]
        return (", ".join(f"{k} {a}" for k, (a, _) in zip(old, pairs, strict=True)),
                ", ".join(f"{k} {b}" for k, (_, b) in zip(old, pairs, strict=True)))
    for digits in range(DIGITS, MOST_DIGITS + 1):
        words = number(old, digits), number(new, digits)
        if words[0] != words[1]:
            return words
    return number(old), number(new)


def signed(value: float | None) -> str:
    """A difference with its sign ("+2.3", "-0.1"): the ASCII minus of every other number
    of the diff (a COM's Δ, a pose, a percentage), so the Δ column has one."""
    if value is None:
        return "–"
    return ("+" if value >= 0 else "-") + number(abs(value))


def percent(old: float | None, new: float | None) -> str:
    """The relative change in %, or "" without one."""
    if old is None or new is None or old == 0 or not math.isfinite(new - old):
        return ""
    return f"{100 * (new - old) / abs(old):+.1f} %"


def headline(result: DiffResult) -> str:
    """One sentence: how many changes, the mass change, the findings introduced."""
    count = len(result.changes)
    words = [f"{count} change{'s' * (count != 1)}" if count else "no semantic change"]
    old, new = result.mass
    if abs(new - old) > 1e-12 * max(old, new, 1e-300):
        change = percent(old, new)
        words.append(f"total mass {number(old)} → {number(new)} kg"
                     + (f" ({change})" if change else ""))
    capacity = result.capacity
    if capacity["old"] is not None and capacity["new"] is not None and \
            abs(capacity["new"] - capacity["old"]) > 1e-9 * max(capacity["old"], 1e-300):
        words.append(f"payload capacity {number(capacity['old'])} → "
                     f"{number(capacity['new'])} kg")
    words.append(f"{len(result.introduced)} finding{'s' * (len(result.introduced) != 1)} "
                 f"introduced, {len(result.resolved)} resolved")
    return "; ".join(words)


def change_rows(result: DiffResult) -> list[list[str]]:
    """element, kind, field, old, new of each change (old and new with the digits that
    tell them apart, `distinct`)."""
    return [[c.element, c.kind, c.field + (f" [{_UNITS[c.field]}]" if _UNITS.get(c.field)
                                            else ""), *distinct(c.old, c.new)]
            for c in result.changes]


def gravity_rows(result: DiffResult) -> list[list[str]]:
    """joint, g old, g new, Δg at q, worst |Δg| over the workspace and where."""
    worst = {w.joint: w for w in result.gravity["worst"]}
    rows = []
    for j, name in enumerate(result.joint_names):
        unit = "N" if result.kinds[j] == "prismatic" else "N·m"
        w = worst.get(name)
        rows.append([name, number(result.gravity["old"][j]), number(result.gravity["new"][j]),
                     signed(result.gravity["delta"][j]),
                     "–" if w is None else f"{signed(w.delta)}"
                     + (f" ({100 * w.relative:.1f} %)" if w.relative is not None else ""),
                     "–" if w is None else where(w.q, w.delta), unit])
    return rows


POSE_SHOWN = 8  # joint values of a pose in a table cell; JSON keeps them all


def where(pose: Sequence[float], delta: float) -> str:
    """The pose of a worst change at two decimals (`pose_words`: alike on every install),
    its first POSE_SHOWN values only (a 100-joint robot's would make 700-character lines),
    or "any" where nothing changed (below 1e-9 N·m, where the pose is rounding's pick)."""
    if abs(delta) <= 1e-9:
        return "any"
    values = np.asarray(pose, dtype=float)
    if len(values) <= POSE_SHOWN:
        return pose_words(values)
    return (f"{pose_words(values[:POSE_SHOWN])} … ({len(values) - POSE_SHOWN} more; "
            "--format json has all)")


GRAVITY_TITLES = ["joint", "g old", "g new", "Δg at q", "worst Δg", "at q", "unit"]


def consequence_rows(result: DiffResult) -> list[list[str]]:
    """quantity, old, new, Δ of the whole robot."""
    old, new = result.mass
    where = " at q" if result.joint_names else ""  # a free body's has no pose
    rows = [["total mass [kg]", number(old), number(new), signed(new - old)],
            [f"centre of mass{where} [m]", number(result.com[0]), number(result.com[1]),
             number([_moved(a, b) for a, b in zip(*result.com, strict=True)])]]
    capacity = result.capacity
    if capacity["old"] is not None or capacity["new"] is not None:
        delta = None if capacity["old"] is None or capacity["new"] is None else \
            capacity["new"] - capacity["old"]
        rows.append([f"payload capacity at {_capacity_frames(capacity)} [kg]",
                     number(capacity["old"]), number(capacity["new"]), signed(delta)])
    sides = [result.condition[side] for side in ("old", "new")]
    for key in ("median", "max") if any(sides) else ():  # none where no side has joints
        before, after = (None if side is None else side[key] for side in sides)
        rows.append([f"cond M(q), {key} of samples", number(before), number(after),
                     percent(before, after)])
    return rows


COM_ROUNDING = 1e-12  # [m]: a centre of mass's Δ below this is rounding, shown as 0


def _moved(old: float, new: float) -> float:
    """A centre-of-mass coordinate's change, rounding's (below COM_ROUNDING) shown as 0:
    the weighted mean of changed masses moves an unchanged coordinate by ~1e-17 m (a
    massless robot's NaN stays NaN)."""
    return 0.0 if abs(new - old) < COM_ROUNDING else new - old


def _capacity_frames(capacity: dict[str, object]) -> str:
    """Where the capacities are: one frame (a renamed link: its new name), or "old → new"
    where the end effector is another link."""
    if capacity.get("moved"):
        return f"{capacity['old_frame']} → {capacity['new_frame']}"
    return str(capacity["frame"])


def trajectory_rows(result: DiffResult) -> list[list[str]]:
    """joint, peak τ old → new, RMS τ old → new, peak/limit old → new."""
    run = result.trajectory
    if run is None:
        return []
    rows = []
    for j, name in enumerate(result.joint_names):
        cells = [name]
        for key in ("peak_tau", "rms_tau", "peak_effort_ratio"):
            old, new = run[key]["old"][j], run[key]["new"][j]
            cells.append(f"{number(old)} → {number(new)}"
                         + (f" ({percent(old, new)})" if percent(old, new) else ""))
        rows.append(cells)
    return rows


TRAJECTORY_TITLES = ["joint", "peak τ", "RMS τ", "peak/limit"]


def finding_rows(result: DiffResult) -> list[list[str]]:
    """status, severity, rule, element, message of each introduced and resolved finding."""
    return ([["introduced", f.severity.label, f.rule, f.subject or "–", f.message]
             for f in result.introduced]
            + [["resolved", f.severity.label, f.rule, f.subject or "–", f.message]
               for f in result.resolved])


def verdict(result: DiffResult) -> str:
    """What decides the exit code, in words."""
    words = [f"{q} changed {c:.1f} % (limit {limit:g} %)" for q, c, limit in result.exceeded]
    code = result.exit_code()
    return f"exit {code}" + (": " + "; ".join(words) if words else
                             f" (--fail-on {result.fail_on}: only introduced findings count)")
