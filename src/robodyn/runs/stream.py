"""Joint states as text: `ros2 topic echo` output, JSON, or `{joint: value}` maps.

One state per item, in any of these forms:

- a sensor_msgs/JointState document as `ros2 topic echo /joint_states` prints it (block
  or --flow-style lists, a `---` line after each; --include-message-info documents and
  "A message was lost!!!" notices are skipped), or as ROS 1 `rostopic echo` prints it;
- the same fields in JSON (`{"name": [...], "position": [...], ...}`);
- per-field maps: `{"position": {"elbow": 0.5}, "velocity": {...}, "effort": {...}}`;
- a map of positions: `{elbow: 30 deg, shoulder: 0.1}` (values may carry units);
- JSON: one value, a list of them, or one per line; YAML: documents separated by `---`.

Maps may give a time `t` [s] (for trajectories; JointState documents have their header
stamp). YAML is read by PyYAML's C loader, one document at a time (`runs.echo`: the echo
commands' floats, aliases bounded).
"""

from __future__ import annotations

import json
import math
import re
import sys
from dataclasses import dataclass
from numbers import Real
from pathlib import Path
from typing import Any, TextIO

from robodyn.errors import InputError, one_line
from robodyn.files import read_input
from robodyn.runs import echo
from robodyn.runs.joint_states import MAX_SECONDS, stamp_problem

MAX_BYTES = 512 * 1024**2
FIRST_STATE_BYTES = 16 * 1024**2  # read at most this for the first state of a stream
_LOST = re.compile(r"^A message was lost!!!\n(?:\t[^\n]*\n)*?\t[^\n]*---\n", re.MULTILINE)
_SEPARATOR = re.compile(r"^---[ \t]*$", re.MULTILINE)
_INFO_KEYS = {"source_timestamp", "received_timestamp"}
_FIELDS = ("position", "velocity", "effort")


@dataclass(frozen=True)
class State:
    """One joint state: per field (position, velocity, effort), values by joint name.

    Values are SI numbers, or text with a unit ("30 deg") from a map; a field not given
    is None. `stamp` is the header stamp or `t` [ns], or None; `timed`: whether it is
    `t` (a time the user wrote, which may be 0), not a header stamp.
    """

    position: dict[str, Any]
    velocity: dict[str, Any] | None
    effort: dict[str, Any] | None
    stamp: int | None
    timed: bool = False


def parse_states(text: str, source: str = "standard input") -> list[State]:
    """Every joint state in the text, in order.

    Raises:
        InputError: naming the source, the document (or JSON value) and the field.
    """
    try:
        return _parse(text, source)
    except RecursionError:
        raise InputError(f"{source}: the joint states are nested too deeply",
                         "a joint state is a map of lists of numbers") from None


def _parse(text: str, source: str) -> list[State]:
    stripped = text.lstrip()
    if not stripped:
        raise InputError(f"{source}: no joint states")
    documents = (_json_documents(text, source) if stripped[0] in "[{" and _is_json(stripped)
                 else _yaml_documents(text, source))
    states = []
    for number, value in documents:
        items = value if isinstance(value, list) else [value]
        for k, item in enumerate(items, start=1):
            if item is None:
                continue
            where = f"{source}: document {number}" + (
                f", item {k}" if isinstance(value, list) else "")
            state = _state(item, where)
            if state is not None:
                states.append(state)
    if not states:
        raise InputError(f"{source}: no joint states")
    return states


def read_first_state(stream: TextIO, source: str = "standard input") -> State:
    """The first joint state of a stream, reading no further than its end (so
    `ros2 topic echo /joint_states | robodyn … --state -` takes one message and exits).

    Each YAML document is parsed once, when its `---` arrives; a JSON value when its
    brackets close. At most `FIRST_STATE_BYTES` are read.
    """
    lines: list[str] = []
    size, depth, json = 0, 0, None
    for line in stream:
        size += len(line)
        if size > FIRST_STATE_BYTES:
            raise InputError(f"{source}: more than {FIRST_STATE_BYTES} bytes before a joint "
                             "state")
        lines.append(line)
        if json is None and line.strip():
            json = line.lstrip()[0] in "[{"
        if json:
            depth = _depth(line, depth)
            if depth <= 0 and _is_json("".join(lines).lstrip()):
                return parse_states("".join(lines), source)[0]
        elif _SEPARATOR.match(line.rstrip("\n")) or line.rstrip().endswith("---"):
            states = _states("".join(lines), source)
            if states:
                return states[0]
            lines = []  # a message-info document or a lost-message notice
    return parse_states("".join(lines), source)[0]


def _depth(line: str, depth: int) -> int:
    """The bracket depth after a line of JSON (brackets inside strings skipped)."""
    quoted = escaped = False
    for char in line:
        if quoted:
            if escaped:
                escaped = False
            elif char == "\\":
                escaped = True
            elif char == '"':
                quoted = False
        elif char == '"':
            quoted = True
        elif char in "[{":
            depth += 1
        elif char in "]}":
            depth -= 1
    return depth


def _states(text: str, source: str) -> list[State]:
    """The states of a text; none (not an error) when it holds only skipped documents."""
    if not text.replace("-", "").strip():
        return []
    try:
        return parse_states(text, source)
    except InputError as exc:
        if exc.message == f"{source}: no joint states":
            return []
        raise


def _is_json(text: str) -> bool:
    """Whether the text starts with a JSON value (YAML flow maps have bare keys)."""
    try:
        json.JSONDecoder().raw_decode(text)
    except json.JSONDecodeError:
        return False
    return True


def _json_documents(text: str, source: str) -> list[tuple[int, object]]:
    decoder, position, number = json.JSONDecoder(), 0, 0
    documents: list[tuple[int, object]] = []
    while True:
        while position < len(text) and text[position].isspace():
            position += 1
        if position == len(text):
            return documents
        number += 1
        try:
            value, position = decoder.raw_decode(text, position)
        except json.JSONDecodeError as exc:
            raise InputError(f"{source}: JSON value {number}: {exc.msg} at line {exc.lineno} "
                             f"column {exc.colno}") from None
        documents.append((number, value))


def _yaml_documents(text: str, source: str) -> list[tuple[int, object]]:
    """The YAML documents, split on `---` lines (so an error names its document)."""
    parts = [x for x in _SEPARATOR.split(_LOST.sub("---\n", text)) if x.strip()]
    return [(number, echo.load(part, f"{source}: document {number}"))
            for number, part in enumerate(parts, start=1)]


def _state(value: object, where: str) -> State | None:
    """One state from a parsed document; None for a message-info document."""
    if not isinstance(value, dict):
        raise InputError(f"{where}: expected a JointState or a {{joint: position}} map, got "
                         f"{type(value).__name__}")
    if _INFO_KEYS & value.keys():
        return None
    stamp, timed = _time(value, where), "t" in value
    if "name" in value or any(isinstance(value.get(f), list) for f in _FIELDS):
        return _joint_state(value, where, stamp, timed)
    if any(f in value for f in _FIELDS):
        maps = {f: _names_map(value.get(f), f"{where}, {f}") for f in _FIELDS}
        if not maps["position"]:
            raise InputError(f"{where}: no positions")
        return State(maps["position"], maps["velocity"] or None, maps["effort"] or None,
                     stamp, timed)
    position = {str(k): v for k, v in value.items() if k != "t"}
    return State(_names_map(position, where), None, None, stamp, timed)


def _time(value: dict[str, object], where: str) -> int | None:
    """The header stamp, or `t` [s], in [ns]; None without either (or a zero stamp).

    Raises:
        InputError: a t that is not finite or beyond 2³² s, a stamp outside
            builtin_interfaces/Time's range (`joint_states.stamp_problem`).
    """
    if "t" in value:
        t = _number(value["t"], f"{where}, t")
        if not (math.isfinite(t) and abs(t) < MAX_SECONDS):
            raise InputError(f"{where}: t = {t:g} s is not a time of a run",
                             f"give t in seconds, within ±{MAX_SECONDS} s")
        return round(t * 1e9)
    header = value.get("header")
    stamp = header.get("stamp") if isinstance(header, dict) else None
    if not isinstance(stamp, dict):
        return None
    sec, nsec = stamp.get("sec", stamp.get("secs")), stamp.get("nanosec", stamp.get("nsecs", 0))
    if not isinstance(sec, int) or not isinstance(nsec, int):
        return None
    problem = stamp_problem(sec, nsec)
    if problem is not None:
        raise InputError(f"{where}: {problem}", "a stamp is seconds since the epoch and "
                         "nanoseconds below one second")
    return sec * 1_000_000_000 + nsec or None


def _joint_state(value: dict[str, object], where: str, stamp: int | None,
                 timed: bool = False) -> State:
    names = value.get("name") or []
    if not isinstance(names, list) or not all(isinstance(n, str) for n in names):
        raise InputError(f"{where}: name is not a list of joint names")
    if "..." in names:
        raise InputError(f"{where}: the names were truncated by ros2 topic echo",
                         "echo with --full-length")
    if len(set(names)) != len(names):
        raise InputError(f"{where}: a joint name appears twice")
    position = _array(value, "position", names, where)
    if not position:
        raise InputError(f"{where}: no positions")
    return State(position, _array(value, "velocity", names, where) or None,
                 _array(value, "effort", names, where) or None, stamp, timed)


def _array(value: dict[str, object], key: str, names: list[str], where: str) -> dict[str, float]:
    values = value.get(key) or []
    if not isinstance(values, list):
        raise InputError(f"{where}: {key} is not a list")
    if values and len(values) != len(names):
        if "..." in values:
            raise InputError(f"{where}: the {key} array was truncated by ros2 topic echo",
                             "echo with --full-length")
        raise InputError(f"{where}: {len(names)} names but {len(values)} {key} values")
    out = {n: _number(v, f"{where}, {key} of '{n}'") for n, v in zip(names, values,
                                                                  strict=False)}
    return {} if key != "position" and all(math.isnan(v) for v in out.values()) else out


def _names_map(value: object, where: str) -> dict[str, float | str]:
    """A {joint: value} map: numbers, or text with a unit."""
    if value is None:
        return {}
    if not isinstance(value, dict):
        raise InputError(f"{where}: expected a {{joint: value}} map")
    out: dict[str, float | str] = {}
    for name, entry in value.items():
        if isinstance(entry, str):
            out[str(name)] = entry
        else:
            out[str(name)] = _number(entry, f"{where}, joint '{one_line(str(name))}'")
    return out


def _number(value: object, where: str) -> float:
    if isinstance(value, bool) or not isinstance(value, Real):
        if value == "...":
            raise InputError(f"{where}: the array was truncated by ros2 topic echo",
                             "echo with --full-length")
        raise InputError(f"{where}: {one_line(repr(value))} is not a number")
    return float(value)


@dataclass(frozen=True)
class StateValues:
    """A joint state's values for a robot's joints: {joint: value} maps (SI numbers or
    text with units), extra joints dropped.

    Attributes:
        q: positions of every robot joint.
        qd, tau: velocities and efforts of every robot joint, or None when not given.
        stamp: the header stamp or t [ns], or None.
        source: where the state came from, for notes.
    """

    q: dict[str, Any]
    qd: dict[str, Any] | None
    tau: dict[str, Any] | None
    stamp: int | None
    source: str


def read_state(source: str | TextIO, joints: list[str]) -> StateValues:
    """The first joint state of a file, of stdin ("-") or of a text stream, for `joints`.

    Raises:
        InputError: no state, or a joint the state does not give a position of; a
            velocity or effort given for some of the joints only.
    """
    if isinstance(source, str) and source != "-":
        text = read_input(Path(source), "joint state", MAX_BYTES).decode("utf-8", "replace")
        state, where = parse_states(text, source)[0], source
    else:
        stream = sys.stdin if source == "-" else source
        where = "standard input" if source == "-" else getattr(stream, "name", "the stream")
        state = read_first_state(stream, where)  # type: ignore[arg-type]
    missing = [name for name in joints if name not in state.position]
    if missing:
        given = ", ".join(list(state.position)[:20]) or "none"
        raise InputError(f"{where}: the joint state has no position for joint"
                         f"{'s' * (len(missing) > 1)} {', '.join(missing[:12])}",
                         f"it has {given}")
    return StateValues({n: state.position[n] for n in joints},
                       _complete_field(state.velocity, joints, "velocity", where),
                       _complete_field(state.effort, joints, "effort", where),
                       state.stamp, where)


def _complete_field(values: dict[str, float | str] | None, joints: list[str], what: str,
                    where: str) -> dict[str, float | str] | None:
    """A velocity or effort map of every joint, or None when the state gives none."""
    if values is None or not any(n in values for n in joints):
        return None
    missing = [n for n in joints if n not in values]
    if missing:
        raise InputError(f"{where}: the joint state gives the {what} of some joints but not "
                         f"of {', '.join(missing[:12])}", f"give every joint's {what}, or none")
    return {n: values[n] for n in joints}
