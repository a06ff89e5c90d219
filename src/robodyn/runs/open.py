"""A run to compute τ(t) for, from any source: a table, a bag, or a stream of states.

- CSV and Parquet tables (`runs.tables`) are streamed in chunks; derivatives are
  derived on overlapping windows.
- Bags (`runs.bags`) and streams of joint states (`ros2 topic echo` YAML or JSON files,
  "-" for stdin; `runs.stream`) are read into arrays of their samples; derivatives are
  derived on the whole arrays.

Whatever the source, `smooth="auto"` chooses the derivation from the run's first rows
(`runs.window_choice`): numpy.gradient where they are noise-free (planned trajectories,
what `simulate` writes), else Savitzky–Golay order 4 over the window of least estimated
q̈ error (recorded positions carry encoder noise that plain differences amplify by 1/h²:
61 rad/s² of q̈ error at 1 kHz for 1e-4 rad of noise). A run too short to judge keeps
its kind's old default: numpy.gradient for tables, 0.05 s fits for bags and streams.

JointState messages are SI by ROS convention (REP 103); `units` still rescales their
positions, velocities and efforts if a driver publishes degrees.

Held joints: a joint the run lacks (a real arm's log has no gripper joints) is held for
the whole run, q̇ = q̈ = 0, at its `RunOptions.hold` value (`--q`), or else at 0, moved
into its limits when 0 lies outside them (`rest_value`); `RunOptions.lock` holds a joint
at a value whatever the run says (`--lock JOINT=VALUE`). `Run.held` and a note say which
joints were held and where. Mimic joints follow their leaders through the model's
coupling; a bag's or stream's mimic joints are read and checked against it (as a table's
mimic columns are), then dropped. A run that carries none of the robot's joints is an
error naming them.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Iterator, Mapping
from dataclasses import dataclass, field, replace
from pathlib import Path

import numpy as np

from robodyn.errors import InputError, NameNotFound
from robodyn.files import read_input, refuse_loop
from robodyn.model import RobotModel
from robodyn.runs.derivatives import Derivation, derive
from robodyn.runs.formats import is_bag
from robodyn.runs.joint_states import TIME_SOURCES, Group, JointStates, merge
from robodyn.runs.stream import MAX_BYTES, parse_states
from robodyn.runs.tables import (
    CHUNK_ROWS,
    Layout,
    default_unit,
    off_coupling,
    open_chunks,
    read_layout,
)
from robodyn.runs.turns import count_turns
from robodyn.runs.window_choice import resolve
from robodyn.runs.windows import Chunk
from robodyn.values import units
from robodyn.values.coerce import as_joint_vector, as_scalar
from robodyn.values.vectors import JOINT_QUANTITY_KINDS, parse_items

STREAM_SUFFIXES = (".yaml", ".yml", ".json")
HELD_NOTES = ("joint not in the run", "joints not in the run", "joint locked", "joints locked")
_BASE_KINDS = (units.ANGLE, units.LENGTH, units.TIME, units.TORQUE, units.FORCE)
_EXAMPLES = {"angle": "deg", "length": "mm", "time": "ms", "torque": "N*m", "force": "N"}


@dataclass(frozen=True)
class RunOptions:
    """How to read a run.

    Attributes:
        topic: the bag's JointState topic (default: its only one).
        time: "auto", "header" or "receive" (bags and streams).
        units: units for values without one, by kind ("angle": "deg", "time": "ms").
        smooth: "auto" (chosen from the data: `runs.window_choice`), "off"
            (numpy.gradient) or a Savitzky–Golay window [s].
        hold: the values [rad] or [m] of joints the run may lack, by name (others:
            `rest_value`).
        lock: joints held at these values [rad] or [m] whether or not the run has them
            (None: at their `hold` value, or `rest_value`).
    """

    topic: str | None = None
    time: str = "auto"
    units: dict[str, str] = field(default_factory=dict)
    smooth: str | float = "auto"
    hold: dict[str, float] = field(default_factory=dict)
    lock: dict[str, float | None] = field(default_factory=dict)


@dataclass
class Run:
    """A run opened for reading.

    Attributes:
        path: what it was read from ("-" for stdin).
        kind: "table", "bag" or "stream".
        rows: its samples.
        derived: the derivatives computed ("qd_elbow", "qdd_elbow", …).
        derivation: how they were computed.
        measured: the joints with measured torques.
        notes: what reading it did (merging, time origin).
        chunks: its rows, SI, in order.
        ignored: known columns not used (a simulate run's qref_<joint> and energies).
        base: whether the rows give a floating base's pose.
        held: the joints held still, by name, at their values [rad] or [m].
    """

    path: str
    kind: str
    rows: int
    derived: tuple[str, ...]
    derivation: Derivation
    measured: tuple[str, ...]
    notes: list[str]
    chunks: Iterator[Chunk]
    ignored: tuple[str, ...] = ()
    base: bool = False
    held: dict[str, float] = field(default_factory=dict)


def rest_value(lower: float | None, upper: float | None) -> float:
    """Where a joint the run lacks is held by default [rad] or [m]: 0, or the limit
    nearest to 0 when 0 is outside [lower, upper]."""
    value = 0.0 if lower is None else max(0.0, lower)
    return value if upper is None else min(value, upper)


def hold_values(robot: RobotModel, value: object) -> dict[str, float]:
    """--q beside a run: the values [rad] or [m] of the joints it gives (every joint when
    positional, the named ones of `name=value` pairs or a map), for joints the run lacks."""
    if value is None:
        return {}
    names = robot.names
    if isinstance(value, str):
        items = parse_items(value, "--q")
        named = {i.name for i in items} if all(i.name for i in items) else set(names)
    else:
        named = {str(k) for k in value} if isinstance(value, dict) else set(names)
    try:
        vector = as_joint_vector(value, names, [j.prismatic for j in robot.joints],  # type: ignore[arg-type]
                                 "q", "--q")
    except NameNotFound as missing:
        raise robot.unknown_joint(missing, "--q") from None
    return {n: float(v) for n, v in zip(names, vector, strict=True) if n in named}


def lock_values(robot: RobotModel, lock: object) -> dict[str, float | None]:
    """--lock JOINT[=VALUE]: {joint: value [rad] or [m], or None (its --q value or
    `rest_value`)}, from a map of values (None or "" for none), or from joint names
    alone (a list of them, or one), each then None."""
    if isinstance(lock, str):
        lock = [lock]
    if not isinstance(lock, Mapping):
        if not isinstance(lock, Iterable):
            raise InputError(f"--lock: expected joint names or a {{joint: value}} map, got "
                             f"{type(lock).__name__}")
        lock = dict.fromkeys(lock)
    out: dict[str, float | None] = {}
    for name, value in lock.items():
        if name not in robot.names:
            raise robot.unknown_joint(NameNotFound("--lock", "joint", str(name), robot.names),
                                      "--lock")
        joint = robot.joints[robot.names.index(name)]
        out[name] = None if value is None or value == "" else as_scalar(
            value, _kind("q", joint.prismatic), f"--lock {name}")
    return out


def run_units(given: str | Mapping[str, str] | None) -> dict[str, str]:
    """The units of a run's values without one, as text ("deg, ms": `parse_units`) or as
    the API's {kind: unit} map ({"angle": "deg"}), whose every key must be a kind (angle,
    length, time, torque, force) and every value a unit of that kind.

    Raises:
        InputError: an unknown kind (a typo would leave its values in SI unsaid), or a
            unit of another kind.
    """
    if given is None or isinstance(given, str):
        return parse_units(given)
    kinds = [kind.name for kind in _BASE_KINDS]
    found: dict[str, str] = {}
    for kind, unit in given.items():
        if kind not in kinds:
            raise InputError(f"--trajectory-units: no kind '{kind}'",
                             f"the kinds are {', '.join(kinds)}")
        parsed = parse_units(unit) if isinstance(unit, str) else {}
        if list(parsed) != [kind]:
            raise InputError(f"--trajectory-units: {kind} '{unit}' is not a unit of {kind}",
                             f"e.g. {{\"{kind}\": \"{_EXAMPLES[kind]}\"}}")
        found[kind] = parsed[kind]
    return found


def parse_units(text: str | None) -> dict[str, str]:
    """"deg, ms" → {"angle": "deg", "time": "ms"}: one unit per kind (angle, length,
    time, torque, force), separated by commas (or spaces between simple units)."""
    if not text or not text.strip():
        return {}
    tokens = [x.strip() for x in (text.split(",") if "," in text else text.split())]
    found: dict[str, str] = {}
    for token in filter(None, tokens):
        parsed = units.parse_unit(token)
        kind = next((k for k in _BASE_KINDS if parsed is not None and parsed[1] == k.dimension),
                    None)
        if kind is None:
            raise InputError(f"--trajectory-units: '{token}' is not a unit of angle, length, "
                             "time, torque or force", "e.g. --trajectory-units \"deg, ms\"")
        if kind.name in found:
            raise InputError(f"--trajectory-units: two {kind.name} units: "
                             f"{found[kind.name]} and {token}")
        found[kind.name] = token
    return found


def parse_smooth(value: str | float | None) -> str | float:
    """--smooth: "auto", "off", or a window ("50 ms", "0.05") in [s]."""
    if value is None:
        return "auto"
    if isinstance(value, str) and value.strip().lower() in ("auto", "off"):
        return value.strip().lower()
    window = as_scalar(value, units.TIME, "--smooth")  # refuses bools, lists, inf too
    if not window > 0:
        raise InputError(f"--smooth: the window must be longer than 0 s, got {window:g}",
                         "give e.g. --smooth \"50 ms\", or --smooth off")
    return window


def open_run(path: str, robot: RobotModel, options: RunOptions | None = None) -> Run:
    """Open a trajectory of any kind for reading.

    Raises:
        InputError: an unreadable run, or one that does not fit the robot.
    """
    options = options or RunOptions()
    unknown = [name for name in [*options.hold, *options.lock] if name not in robot.names]
    if unknown:
        raise NameNotFound("--lock" if unknown[0] in options.lock else "--q", "joint",
                           unknown[0], robot.names)
    if options.time not in TIME_SOURCES:
        raise InputError(f"unknown time source '{options.time}'",
                         f"use {', '.join(TIME_SOURCES)}")
    if path != "-":
        refuse_loop(path, "trajectory")
    if path == "-" or Path(path).suffix.lower() in STREAM_SUFFIXES:
        return _from_states(path, "stream", _read_stream(path, robot, options), robot, options)
    if is_bag(path):
        _no_time_unit(path, options)
        # bags only: their readers (lz4, the CDR codec, rosbags) stay off a table's path
        from robodyn.runs.bags import read_bag

        states = read_bag(path, _every_name(robot), options.topic, options.time,
                          holdable=True, turns=_continuous(robot))
        return _from_states(path, "bag", states, robot, options)
    if options.topic is not None:
        raise InputError(f"{path}: --topic is for bags, not tables")
    return _from_table(path, robot, options)


def _derivation(smooth: str | float) -> Derivation:
    """--smooth as a derivation: "auto" is chosen from the data once they are read."""
    if smooth in ("off", "auto"):
        return Derivation("gradient" if smooth == "off" else "auto")
    return Derivation("savgol", float(smooth))


def _from_table(path: str, robot: RobotModel, options: RunOptions) -> Run:
    layout = read_layout(path, robot, options.units, holdable=True)
    how, chunks = open_chunks(layout, robot, _derivation(options.smooth))
    held = _held(robot, layout.absent, options)
    notes = [*_held_notes(robot, held, layout.absent), *_coupled_notes(layout)]
    return Run(path, "table", layout.rows, _unheld(layout.derived, held), how,
               layout.measured, notes, _holding(chunks, robot, held), layout.ignored,
               any(key[0] == "base" for key in layout.columns), held)


def _coupled_notes(layout: Layout) -> list[str]:
    """The note on a table's mimic-joint columns: checked through the coupling, ignored."""
    if not layout.coupled:
        return []
    shown = ", ".join(c.column for c in layout.coupled[:8]) + (
        " …" if len(layout.coupled) > 8 else "")
    return [f"mimic joint columns {shown}: checked against their leaders through the "
            "coupling (q = multiplier · q_leader + offset), otherwise ignored (a mimic "
            "joint follows its leader)"]


def _held(robot: RobotModel, absent: tuple[str, ...], options: RunOptions
          ) -> dict[str, float]:
    """The joints held and their values [rad] or [m]: --lock's, then the absent ones at
    their --q value or `rest_value`; in the robot's joint order."""
    held = {}
    for joint in robot.joints:
        if joint.name in options.lock or joint.name in absent:
            value = options.lock.get(joint.name)
            held[joint.name] = value if value is not None else options.hold.get(
                joint.name, rest_value(joint.lower, joint.upper))
    return held


def _held_notes(robot: RobotModel, held: dict[str, float], absent: tuple[str, ...]
                ) -> list[str]:
    """What holding did, in one note per kind (absent, locked)."""
    unit = {j.name: "m" if j.prismatic else "rad" for j in robot.joints}
    notes = []
    for names, why in (([n for n in held if n in absent], "not in the run"),
                       ([n for n in held if n not in absent], "locked")):
        if names:
            shown = ", ".join(f"{n} = {held[n]:g} {unit[n]}" for n in names)
            notes.append(f"joint{'s' * (len(names) > 1)} {why}, held still (q̇ = q̈ = 0): "
                         f"{shown}" + (" (give other values with --q or --lock JOINT=VALUE)"
                                       if why == "not in the run" else ""))
    return notes


def _unheld(derived: tuple[str, ...], held: dict[str, float]) -> tuple[str, ...]:
    """The derived columns, held joints' left out (theirs are 0)."""
    return tuple(c for c in derived if c.partition("_")[2] not in held)


def _holding(chunks: Iterator[Chunk], robot: RobotModel, held: dict[str, float]
             ) -> Iterator[Chunk]:
    """The chunks with the held joints at their values, q̇ = q̈ = 0."""
    columns = [robot.names.index(name) for name in held]
    values = np.array(list(held.values()))
    for chunk in chunks:
        if columns:
            chunk.q[:, columns] = values
            chunk.qd[:, columns] = 0.0
            chunk.qdd[:, columns] = 0.0
        yield chunk


def _no_time_unit(path: str, options: RunOptions) -> None:
    if "time" in options.units:
        raise InputError(f"{path}: --trajectory-units {options.units['time']}: the times of "
                         "joint states are stamps, in ns", "leave the time unit out")


def _from_states(path: str, kind: str, states: JointStates, robot: RobotModel,
                 options: RunOptions) -> Run:
    """A run of merged joint states: scaled, derivatives derived on the whole arrays."""
    names = robot.names
    q, qd, tau = _scaled(states, robot, options.units)
    states, (q, qd, tau), followers = _followers(path, states, robot, (q, qd, tau))
    q, wraps = count_turns(q, np.array([j.name in _continuous(robot) for j in robot.joints]))
    rows = len(states.t)
    how = resolve(_derivation(options.smooth), states.t, q, qd, kind,
                  np.array([not j.prismatic for j in robot.joints]))
    if rows < max(how.samples, 3):
        raise InputError(f"{path}: {rows} samples are too few to derive q̈"
                         + (f" with a Savitzky–Golay window of {how.samples} samples"
                            if how.samples else ""),
                         "record a longer run" + (", or give --smooth off" if how.samples
                                                  else ""))
    given = np.zeros(len(names), dtype=bool) if qd is None else ~np.isnan(qd).all(axis=0)
    held = _held(robot, states.absent, options)
    q[:, [names.index(n) for n in held]] = list(held.values())
    _check_followers(path, robot, states.t, q, qd, followers)
    speed, acceleration = derive(states.t, q, qd, None, how)
    derived = _unheld(tuple([f"qd_{n}" for n, g in zip(names, given, strict=True) if not g]
                            + [f"qdd_{n}" for n in names]), held)
    measured = () if tau is None else tuple(
        n for n, col in zip(names, tau.T, strict=True) if not np.isnan(col).all())
    notes = states.notes + _turn_notes(names, wraps) + _held_notes(robot, held, states.absent)
    chunks = _holding(_slices(states.t, q, speed, acceleration, tau if measured else None),
                      robot, held)
    return Run(path, kind, rows, derived, how, measured, notes, chunks, held=held)


def _every_name(robot: RobotModel) -> list[str]:
    """The joints a run's messages are read for: the user's, then the mimic joints (whose
    values are checked against their leaders, `_check_followers`)."""
    return [joint.name for joint in robot.every_joint]


def _continuous(robot: RobotModel) -> set[str]:
    """The continuous joints' names (their angles count turns: `runs.turns`)."""
    return {joint.name for joint in robot.every_joint if joint.type == "continuous"}


def _followers(path: str, states: JointStates, robot: RobotModel, arrays: tuple
               ) -> tuple[JointStates, tuple, tuple]:
    """The states of the user's joints only, their (q, q̇, τ) arrays, and the mimic
    joints' recorded (q, q̇) columns (NaN where a message lacks them; q̇ None if none).

    Raises:
        InputError: messages that carry mimic joints but none of the user's joints.
    """
    n = len(robot.names)
    absent = tuple(name for name in states.absent if name in robot.names)
    if len(absent) == n and n:
        raise InputError(f"{path}: no joint{'s' * (n > 1)} {', '.join(robot.names[:12])}"
                         f"{' …' if n > 12 else ''} in the joint states, only mimic joints",
                         "a mimic joint follows its leader: record the leaders")
    q, qd, tau = arrays
    followers = (q[:, n:], None if qd is None else qd[:, n:])
    trimmed = (q[:, :n], None if qd is None else qd[:, :n], None if tau is None else tau[:, :n])
    kept = replace(states, position=trimmed[0], velocity=trimmed[1], effort=trimmed[2],
                   absent=absent)
    return kept, trimmed, followers


def _check_followers(path: str, robot: RobotModel, t: np.ndarray, q: np.ndarray,
                     qd: np.ndarray | None, followers: tuple) -> None:
    """Refuse a recorded mimic joint's position (or velocity) off its coupling with its
    leader, q = multiplier · q_leader + offset, as a table's mimic columns are.

    Raises:
        InputError: naming the sample, its t, the joint, its value and the coupled one.
    """
    for k, mimic in enumerate(robot.mimics):
        for what, values, leader, offset in (
                ("position", followers[0], q, mimic.offset),
                ("velocity", followers[1], qd, 0.0)):
            if values is None or leader is None:
                continue
            expected = mimic.multiplier * leader[:, mimic.driver] + offset
            row = off_coupling(values[:, k], expected)
            if row is not None:
                raise InputError(
                    f"{path}: sample {row + 1} (t = {t[row]:.9g} s), mimic joint "
                    f"'{mimic.name}': {what} {values[row, k]:g}, but its coupling gives "
                    f"{expected[row]:g} ({mimic.multiplier:g} × the {what} of "
                    f"'{robot.names[mimic.driver]}' + {offset:g})",  # type: ignore[index]
                    "a mimic joint follows its leader: is the URDF's <mimic> the robot's?")


def _turn_notes(names: list[str], wraps: np.ndarray) -> list[str]:
    """One note per continuous joint whose recorded angle wraps (`runs.turns`)."""
    return [f"joint '{name}' (continuous): its angle wraps by a turn in {count} step"
            f"{'s' * (count > 1)} (a jump of more than π between samples): counted in turns "
            "for its derivatives (the pose is the same)"
            for name, count in zip(names, wraps.tolist(), strict=True) if count]


def _scaled(states: JointStates, robot: RobotModel, defaults: dict[str, str]) -> tuple:
    """Positions, velocities and efforts in SI, from the units the user says they are
    (columns: the user's joints, then the mimic joints)."""
    if not defaults:
        return states.position, states.velocity, states.effort
    out: list[np.ndarray | None] = []
    for quantity, values in (("q", states.position), ("qd", states.velocity),
                             ("tau", states.effort)):
        if values is None:
            out.append(None)
            continue
        factors = [units.to_si(1.0, unit, _kind(quantity, j.prismatic), "--trajectory-units")
                   if (unit := default_unit(defaults, quantity, j.prismatic)) else 1.0
                   for j in robot.every_joint]
        out.append(values * np.array(factors))
    return tuple(out)


def _kind(quantity: str, prismatic: bool) -> units.Kind:
    return JOINT_QUANTITY_KINDS[quantity][int(prismatic)]


def _slices(t: np.ndarray, q: np.ndarray, qd: np.ndarray, qdd: np.ndarray,
            tau: np.ndarray | None) -> Iterator[Chunk]:
    for start in range(0, len(t), CHUNK_ROWS):
        rows = slice(start, start + CHUNK_ROWS)
        yield Chunk(t[rows], q[rows], qd[rows], qdd[rows], None if tau is None else tau[rows])


def _read_stream(path: str, robot: RobotModel, options: RunOptions) -> JointStates:
    """The joint states of a YAML/JSON file, or of stdin ("-"), merged by time."""
    _no_time_unit(path, options)
    if path == "-":
        text = sys.stdin.read(MAX_BYTES + 1)
        source = "standard input"
    else:
        text = read_input(Path(path), "trajectory", MAX_BYTES).decode("utf-8", "replace")
        source = path
    if len(text) > MAX_BYTES:
        raise InputError(f"{source}: more than {MAX_BYTES} bytes of joint states")
    states = parse_states(text, source)
    wanted = set(_every_name(robot))
    seen: set[str] = set()
    buckets: dict[tuple, list[tuple[int, int, object]]] = {}
    for number, state in enumerate(states):
        if state.stamp is None:
            raise InputError(f"{source}: joint state {number + 1} has no header stamp or t",
                             "a trajectory needs times: echo JointState messages, or give "
                             "t [s] in each map")
        seen.update(state.position)
        names = tuple(n for n in state.position if n in wanted)
        key = (names, state.velocity is not None, state.effort is not None)
        buckets.setdefault(key, []).append((number, state.stamp, state))
    groups = [_group(key, items, robot, source) for key, items in buckets.items() if key[0]]
    receive = np.array([s.stamp for s in states], dtype=np.int64)
    time = ("given" if all(s.timed for s in states) else
            "header" if options.time != "receive" else "receive")
    try:
        return merge(groups, receive, _every_name(robot), time, seen, holdable=True,
                     turns=_continuous(robot))
    except InputError as exc:
        raise InputError(f"{source}: {exc.message}", exc.hint) from None


def _group(key: tuple, items: list, robot: RobotModel, source: str) -> Group:
    """States of the same joints as one group, their values in SI."""
    names, has_v, has_e = key
    prismatic = {j.name: j.prismatic for j in robot.every_joint}

    def rows(field_name: str, quantity: str) -> np.ndarray:
        out = np.full((len(items), len(names)), np.nan)
        for r, (number, _, state) in enumerate(items):
            values = getattr(state, field_name)
            for c, name in enumerate(names):
                if name in values:
                    out[r, c] = _si(values[name], _kind(quantity, prismatic[name]),
                                    f"{source}: joint state {number + 1}, {field_name} of "
                                    f"'{name}'")
        return out

    return Group(np.array([i for i, _, _ in items]), np.array([s for _, s, _ in items],
                                                              dtype=np.int64),
                 names, rows("position", "q"), rows("velocity", "qd") if has_v else None,
                 rows("effort", "tau") if has_e else None)


def _si(value: object, kind: units.Kind, where: str) -> float:
    """A state's value: a number (SI), or text with a unit ("30 deg")."""
    if isinstance(value, str):
        return as_scalar(value, kind, where)
    return float(value)  # type: ignore[arg-type]


__all__ = ["Run", "RunOptions", "open_run", "parse_smooth", "parse_units", "rest_value"]
