"""What the table-like formats (terminal, Markdown, CSV) share: headings, cells, footers."""

from __future__ import annotations

from typing import Any, TypedDict

import numpy as np

from robodyn.results import Column, Result, format_number
from robodyn.values.units import Kind

_SYMBOLS = {"q": "q", "qd": "q̇", "qdd": "q̈", "tau": "τ"}


# The facts of a result's info that the footer reads (see `calc.floating`, `calc.robot`,
# `dynamics.floating_run`, `dynamics.simulation.floating_summary`, which write them).
class BaseFacts(TypedDict, total=False):
    """info["base"]: a floating base's wrench [N, N·m] or acceleration [m/s², rad/s²] at a
    pose, or the peaks and RMS over a run [N, N·m, s]."""

    frame: str
    wrench: list[float] | None
    acceleration: list[float] | None
    peak_force: float
    peak_force_time: float
    rms_force: float
    peak_moment: float
    peak_moment_time: float
    rms_moment: float


class ContactFacts(TypedDict, total=False):
    """One of info["contacts"]: the force [N] (and moment [N·m]) the environment applies
    at a pose, or the normal force's range and the peak friction ratio over a run."""

    frame: str
    kind: str
    force: list[float]
    moment: list[float] | None
    unloaded: bool
    normal_force: float
    friction_ratio: float | None
    cop: list[float] | None
    min_normal_force: float
    peak_normal_force: float
    peak_friction_ratio: float | None


class TorqueRange(TypedDict):
    """info["torque_range"]: each joint's least and largest torque [N·m] or [N] (None:
    unbounded)."""

    over: str
    joints: dict[str, list[float | None]]


class FrameMotion(TypedDict, total=False):
    """One contact frame of info["contact_motion"]: whether the state moves it."""

    frame: str
    violated: bool


class ContactMotion(TypedDict, total=False):
    """info["contact_motion"]: whether the state keeps the contact frames still."""

    violated: bool
    contacts: list[FrameMotion]


def _rotational_first(kind: Kind) -> tuple[int, int]:
    """Sort key: a revolute joint's kind (angle, torque) before a prismatic one's."""
    return (-kind.dimension[3], -kind.dimension[1])


def _column_units(col: Column) -> list[Kind]:
    """A column's kinds, revolute's before prismatic's ([N·m, N] for τ)."""
    unique = {kind.pretty: kind for kind in col.kinds if kind.pretty}
    return sorted(unique.values(), key=_rotational_first)


def headings(result: Result, columns: list[Column] | None = None) -> list[str]:
    """'joint', each column's title with its unit; a column of mixed units (revolute and
    prismatic joints) names both, revolute's first: "τ [N·m | N]" (`mixed_units_note`
    says which joints are prismatic). Of the main table, or of `columns` (a group's)."""
    titles = ["joint"]
    for col in result.columns if columns is None else columns:
        units = [] if col.text is not None else _column_units(col)
        titles.append(f"{col.title} [{' | '.join(k.pretty for k in units)}]" if units
                      else col.title)
    return titles


def mixed_units_note(result: Result) -> list[str]:
    """The line under a table whose columns mix units: which joints take the second."""
    prismatic: list[str] = []
    for col in result.all_columns():
        units = [] if col.text is not None else _column_units(col)
        if len(units) > 1:
            prismatic += [name for name, kind in zip(result.joints, col.kinds, strict=False)
                          if kind.pretty and kind.pretty != units[0].pretty]
    if not prismatic:
        return []
    names = ", ".join(dict.fromkeys(prismatic))
    return [f"units [revolute | prismatic]: prismatic joints {names}"]


def _scale(col: Column) -> float:
    """The largest finite magnitude of a computed column (0 for a given one, whose small
    values are values, not noise)."""
    if col.given:
        return 0.0
    finite = col.values[np.isfinite(col.values)]
    return float(np.abs(finite).max()) if finite.size else 0.0


def cells(result: Result, columns: list[Column] | None = None) -> list[list[str]]:
    """One row per joint; rounding noise beside large values prints as 0; units are in
    the headings. Of the main table, or of `columns`."""
    columns = result.columns if columns is None else columns
    scales = [_scale(col) for col in columns]
    rows = []
    for i, name in enumerate(result.joints):
        row = [name]
        for col, scale in zip(columns, scales, strict=True):
            row.append(col.text[i] if col.text is not None
                       else format_number(col.values[i], scale))
        rows.append(row)
    return rows


def matrix_rows(names: list[str], matrix: np.ndarray) -> list[list[str]]:
    """Rows of a square matrix for people, noise below 1e-12 of its largest entry as 0."""
    scale = float(np.abs(matrix).max(initial=0.0))
    return [[name] + [format_number(v, scale) for v in matrix[i]]
            for i, name in enumerate(names)]


def _fact(value: object, scale: float = 0.0) -> str:
    """A fact for people: numbers trimmed (noise below 1e-12 of `scale` as 0), lists
    space-separated, dicts as key=value."""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, float):
        return format_number(value, scale)
    if isinstance(value, list | tuple):
        return " ".join(_fact(v, scale) for v in value)
    if isinstance(value, dict):
        return "; ".join(f"{k} {_fact(v)}" for k, v in value.items())
    return "none" if value is None else str(value)


def _vector(values: list[float], unit_names: list[str]) -> str:
    """'0 0.5 1 [rad]'; with revolute and prismatic joints '0 0 0.1 0 [rad | m]', as the
    tables' headings (revolute's unit first)."""
    pretty = [_pretty(u) for u in unit_names if u]
    units = sorted(set(pretty), key=lambda u: (not ("rad" in u or "N·m" in u), pretty.index(u)))
    return " ".join(format_number(v) for v in values) + (f" [{' | '.join(units)}]" if units
                                                          else "")


def _pretty(si: str) -> str:
    return si.replace("*", "·").replace("^2", "²")


def _settings(settings: dict[str, Any], unit_names: dict[str, list[str]]) -> str:
    """A simulation's settings for people: "controller pd-gravity; dt 0.001 s; …"."""
    parts = []
    gain_units = settings.get("gain_units", {})
    for key, value in settings.items():
        if key == "dt":
            parts.append(f"dt {format_number(value)} s")
        elif key == "target" and "q" in unit_names:
            parts.append(f"target {_vector(value, unit_names['q'])}")
        elif key in gain_units:
            parts.append(f"{key} {_vector(value, gain_units[key])}")
        elif key != "gain_units":
            parts.append(f"{key} {_fact(value)}")
    return "; ".join(parts)


def input_lines(inputs: dict[str, Any]) -> list[str]:
    """The inputs a result was computed for, as 'name: value' lines for a footer."""
    lines = []
    state = [f"{_SYMBOLS[key]} = {_vector(inputs[key], inputs['units'][key])}"
             for key in ("q", "qd", "qdd", "tau") if key in inputs]
    if state:
        lines.append(("start: " if "simulation" in inputs else "state: ") + "; ".join(state))
    if "simulation" in inputs:
        lines.append("simulation: " + _settings(inputs["simulation"], inputs.get("units", {})))
    if "trajectory" in inputs:
        lines.append(f"trajectory: {inputs['trajectory']}")
    loads = []
    if "gravity" in inputs:
        loads.append(f"gravity {_fact(inputs['gravity'])} m/s²")
    payload = inputs.get("payload")
    if "payload" in inputs:
        loads.append("payload none" if payload is None else
                     f"payload {format_number(payload['mass'])} kg at {payload['frame']} "
                     f"(CoM {_fact(payload['com'])} m)")
    if "rotors" in inputs:
        loads.append(f"rotors {_fact(inputs['rotors'])}")
    if "friction" in inputs:
        loads.append("friction " + ("URDF <dynamics>" if inputs["friction"] else "off")
                     + (f" (rotor file for {', '.join(inputs['friction_from_rotors'])})"
                        if inputs.get("friction_from_rotors") else ""))
    if loads:
        lines.append("loads: " + "; ".join(loads))
    wrench = inputs.get("wrench")
    if wrench:
        lines.append(f"wrench at {wrench['frame']} ({wrench['reference']}, exerted by the "
                     f"robot): force {_fact(wrench['force'])} N, moment "
                     f"{_fact(wrench['moment'])} N·m")
    base = inputs.get("base")
    if base:
        lines.append(f"floating base {base['frame']}: pose {_fact(base['pose'][:3])} m, "
                     f"quaternion {_fact(base['pose'][3:])}" + (
                         f"; twist {_fact(base['twist'])}" if any(base["twist"]) else "") + (
                         f"; acceleration {_fact(base['acceleration'])}"
                         if any(base["acceleration"]) else ""))
    if inputs.get("contacts"):
        lines.append(f"contacts: {', '.join(inputs['contacts'])}")
    versions = inputs.get("versions")
    if versions:
        lines.append(", ".join(f"{name} {version}" for name, version in versions.items()))
    return lines


def _base_line(base: BaseFacts, weight: float) -> str:
    """A floating base's wrench or acceleration, with units (noise beside the weight: 0)."""
    where = f"base {base['frame']} (world axes, at its origin)"
    wrench = base.get("wrench")
    if wrench is not None:
        f, m = wrench[:3], wrench[3:]
        return (f"{where}: the environment must apply force {_fact(f, weight)} N, moment "
                f"{_fact(m, weight)} N·m")
    if base.get("peak_force") is not None:  # over a run
        return (f"{where}: the environment must apply up to {format_number(base['peak_force'])}"
                f" N (at t = {format_number(base['peak_force_time'])} s; RMS "
                f"{format_number(base['rms_force'])} N) and "
                f"{format_number(base['peak_moment'])} N·m (at t = "
                f"{format_number(base['peak_moment_time'])} s; RMS "
                f"{format_number(base['rms_moment'])} N·m)")
    a = base.get("acceleration") or [0.0] * 6
    return f"{where}: acceleration {_fact(a[:3])} m/s², angular {_fact(a[3:])} rad/s²"


def _contact_line(contact: ContactFacts, scale: float) -> str:
    """One contact's force (applied by the environment to the robot), with units."""
    if "peak_normal_force" in contact:  # over a run
        return (f"contact {contact['frame']} ({contact['kind']}): normal force "
                f"{format_number(contact['min_normal_force'])} to "
                f"{format_number(contact['peak_normal_force'])} N, friction ratio up to "
                f"{format_number(contact['peak_friction_ratio'])}")
    line = (f"contact {contact['frame']} ({contact['kind']}): force "
            f"{_fact(contact['force'], scale)} N (world axes, on the robot)")
    if contact.get("moment") is not None:
        line += f", moment {_fact(contact['moment'], scale)} N·m"
    if contact.get("unloaded"):
        line += "; unloaded (no force: no friction needed)"
    elif "normal_force" in contact:
        ratio = contact["friction_ratio"]
        line += (f"; normal {format_number(contact['normal_force'], scale)} N, friction ratio "
                 + ("∞ (it pulls)" if ratio is None else format_number(ratio, 1.0)))
    if contact.get("cop") is not None:
        line += f"; centre of pressure {_fact(contact['cop'])} m in its frame"
    return line


def _range_line(ranges: TorqueRange) -> str:
    """Each joint's least and largest torque over the valid contact forces."""
    def bound(value: float | None, sign: str) -> str:
        return f"{sign}∞" if value is None else format_number(value)

    parts = [f"{name} {bound(low, '−')} … {bound(high, '+')}"
             for name, (low, high) in ranges["joints"].items()]
    return ("joint torques over the contact forces inside every friction cone [N·m or N]: "
            + ", ".join(parts))


def _motion_line(motion: ContactMotion) -> str:
    """Whether the state keeps the contact frames still."""
    moving = [c["frame"] for c in motion["contacts"] if c["violated"]]
    if not moving:
        return "contact frames: still (J q̇ = 0, J q̈ + J̇ q̇ = 0)"
    return f"contact frames moved by the state: {', '.join(moving)} (the contact is violated)"


def info_lines(result: Result) -> list[str]:
    """The result's facts as lines (the wrench's is in the inputs), with units."""
    lines = []
    gravity = float(np.linalg.norm(result.inputs.get("gravity") or [0.0]))
    weight = float(result.info.get("total_mass") or 0.0) * max(gravity, 1.0)
    for key, value in result.info.items():
        if key in ("wrench", "limits_exceeded", "derivatives", "floating_base",
                   "contact_forces") or value is None:
            continue  # the wrench is in the inputs; the notes say in words how derived,
            # and a simulate run's base and contacts, with units
        if key == "base":
            lines.append(_base_line(value, weight))
        elif key == "contacts":
            lines += [_contact_line(contact, weight) for contact in value]
        elif key == "torque_range":
            lines.append(_range_line(value))
        elif key == "contact_motion":
            lines.append(_motion_line(value))
        elif key == "total_mass":
            lines.append(f"total mass: {format_number(value)} kg")
        elif key == "com":
            lines.append(f"centre of mass: {_fact(value)} m (world)")
        else:
            lines.append(f"{key.replace('_', ' ')}: {_fact(value)}")
    return lines


def footer(result: Result) -> list[str]:
    """Everything under a table: which joints take the second unit, facts, notes, inputs."""
    return mixed_units_note(result) + info_lines(result) + result.notes + \
        input_lines(result.inputs)
