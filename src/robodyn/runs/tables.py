"""Trajectory tables: CSV and Parquet files of q(t), read in chunks.

A trajectory is a table with a column `t` and, per joint, `q_<joint>` and optionally
`qd_<joint>`, `qdd_<joint>`, and `tau_<joint>`: a measured torque (a recorded effort,
or the torque `robodyn simulate` applied), which the model's τ is then compared with.
Values are SI (s; rad or m, per second, per second squared; N·m or N) unless a header
names a unit (`t [ms]`, `q_elbow [deg]`, `qd_elbow [deg/s]`, `tau_elbow [N*m]`) or
`default_units` gives one for the columns without. CSV and Parquet are read with
pyarrow, chunk by chunk, so memory stays bounded at any length; missing derivatives
are computed on overlapping windows (`runs.windows`), so every row gets exactly the value
a whole-file computation gives.

A floating-base robot's table may give the base's pose per row: `base_x`, `base_y`,
`base_z` [m] and either `base_roll`, `base_pitch`, `base_yaw` [rad] (R = Rz Ry Rx) or a
unit quaternion `base_qx`, `base_qy`, `base_qz`, `base_qw` (world axes); the base's twist
and acceleration are derived from it like q̇ and q̈. Without them the base is held at
the origin.
"""

from __future__ import annotations

import difflib
import itertools
import re
from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from robodyn.errors import InputError, one_line
from robodyn.files import input_status
from robodyn.model import RobotModel
from robodyn.model.rotations import quaternions_from_rpy
from robodyn.runs.derivatives import WINDOW_PROBE, Derivation
from robodyn.runs.formats import FORMATS, arrow_source, format_of
from robodyn.runs.torque_writer import TorqueWriter
from robodyn.runs.turns import count_turns
from robodyn.runs.window_choice import PROBE_ROWS, resolve
from robodyn.runs.windows import Chunk, Piece, concatenate, derived_chunks
from robodyn.values import units

if TYPE_CHECKING:
    import pyarrow as pa
    import pyarrow.csv as pacsv

MAX_BYTES = 4 * 1024**3  # a trajectory file robodyn reads at most (streamed)
MAX_COLUMNS = 10_000
#: Rows of a Parquet file: at most MAX_ROWS (what `excite` writes at most; a bag holds
#: 5 000 000 messages), and at most ROWS_PER_BYTE a byte of the file or FREE_ROWS,
#: whichever is more.
#: A moving joint's float column takes about a byte a row or more however it is encoded,
#: so real files stay 8× below the ratio, while a forged one (a delta-encoded t, constant
#: q) can declare 10 000 000 rows in 355 kB and take a minute to read. A CSV's rows are
#: bounded by its bytes (MAX_BYTES).
MAX_ROWS = 10_000_000
ROWS_PER_BYTE = 8
FREE_ROWS = 1_000_000
MAX_TIME = 1e12  # [s] |t| of any row (~32 000 years): steps stay finite, squares too
MIMIC_TOLERANCE = 1e-4  # a mimic joint's column may be off its coupling by this × (1 + |value|)
MIN_STEP = 1e-9  # [s] between rows (a ROS stamp's resolution): 1/step stays finite
CHUNK_ROWS = 16_384  # rows per chunk: ~40 ms of work each, and ~240 MB peak at any length
BLOCK_BYTES = 1 << 20  # pyarrow's CSV blocks: 1 MiB parses fastest and holds least memory
COUNTED_BYTES = 64 * 1024**2  # up to this size, a CSV's rows are counted before reading
_HEADER = re.compile(r"^\s*(\S.*?)\s*(?:\[([^\[\]]*)\])?\s*$")
_QUANTITY_KIND = {"q": (units.ANGLE, units.LENGTH),
                  "qd": (units.ANGULAR_VELOCITY, units.VELOCITY),
                  "qdd": (units.ANGULAR_ACCELERATION, units.ACCELERATION),
                  "tau": (units.TORQUE, units.FORCE)}
QUANTITIES = tuple(_QUANTITY_KIND)
__all__ = ["FORMATS", "Chunk", "FloatingPoseError", "Layout", "TorqueWriter", "format_of",
           "open_chunks", "read_chunks", "read_layout"]
#: Per-joint columns a simulate run adds besides tau_<joint> (the controller's desired q):
#: known, their units checked, and not used as inputs.
RUN_QUANTITY_KIND = {"qref": (units.ANGLE, units.LENGTH)}
#: The energy columns of a simulate run [J], likewise known and not used as inputs.
ENERGY_COLUMNS = ("kinetic_energy", "potential_energy", "total_energy")
#: A floating base's pose columns, in the order of `("base", k)` in `Layout.columns`.
BASE_POSITION = ("base_x", "base_y", "base_z")
BASE_RPY = ("base_roll", "base_pitch", "base_yaw")
BASE_QUATERNION = ("base_qx", "base_qy", "base_qz", "base_qw")
BASE_COLUMNS = (*BASE_POSITION, *BASE_RPY, *BASE_QUATERNION)
_BASE_KIND = {**dict.fromkeys(BASE_POSITION, units.LENGTH), **dict.fromkeys(BASE_RPY, units.ANGLE),
              **dict.fromkeys(BASE_QUATERNION, units.NUMBER)}
#: A simulate run's contact forces f_<frame>_x|y|z [N] and moments m_<frame>_x|y|z [N·m]
#: (world axes), known and not used.
_CONTACT_FORCE = re.compile(r"^([fm])_(.+)_[xyz]$")


class FloatingPoseError(InputError):
    """A run gives a floating base's pose (`column`) for a robot fixed to the world."""

    def __init__(self, message: str, hint: str, column: str) -> None:
        super().__init__(message, hint)
        self.column = column


@dataclass(frozen=True)
class Coupled:
    """A mimic joint's column: q = multiplier · q_leader + offset (q̇, q̈: no offset).

    Attributes:
        quantity: "q", "qd", "qdd" or "tau"; column: the file's column name.
        joint, leader: the mimic joint's name and its leader's; driver: the leader's index.
    """

    quantity: str
    column: str
    joint: str
    leader: str
    driver: int
    multiplier: float
    offset: float


@dataclass(frozen=True)
class Layout:
    """How a trajectory file's columns map onto a robot's joints.

    Attributes:
        path: the file.
        columns: per (quantity, joint index), the file's column name; a floating base's
            pose columns as ("base", index in BASE_COLUMNS).
        scale: per file column, the factor to SI.
        derived: the derivative columns computed from q(t) ("qd_elbow", …).
        rows: the number of data rows; for a CSV file of more than COUNTED_BYTES, an
            estimate from its first block (for progress; the rows are checked as read).
        measured: the joints with a measured torque column (tau_<joint>).
        ignored: known columns that are not inputs (a simulate run's qref_<joint> and
            energies).
        exact: whether `rows` is exact.
        absent: the joints without a q_<joint> column (`read_layout(holdable=True)`):
            read as 0, for the caller to hold.
        coupled: a mimic joint's columns (`Coupled`): not inputs (the joint follows its
            leader), checked against the leader's values through the coupling
            (`MIMIC_TOLERANCE`), then ignored.
    """

    path: str
    columns: dict[tuple[str, int], str]
    time: str
    scale: dict[str, float]
    derived: tuple[str, ...]
    rows: int
    measured: tuple[str, ...] = ()
    ignored: tuple[str, ...] = ()
    exact: bool = True
    absent: tuple[str, ...] = ()
    coupled: tuple[Coupled, ...] = ()


def _whole_names(robot: RobotModel) -> set[str]:
    """The per-joint column names whose joint name has brackets (`q_j[1]`): read whole,
    not as `q_j` in unit `1` (a unit then follows them: `q_j[1] [deg]`)."""
    names = [*robot.names, *(joint.name for joint in robot.mimics)]
    return {f"{p}_{name}" for name in names if "[" in name or "]" in name
            for p in (*_QUANTITY_KIND, *RUN_QUANTITY_KIND)}


def _header(name: str, path: str) -> tuple[str, str]:
    """'q_elbow [deg]' → ('q_elbow', 'deg')."""
    match = _HEADER.match(name)
    if match is None or not match.group(1):
        raise InputError(f"{path}: column '{one_line(name)}' is not a name with an optional "
                         "[unit]", "write e.g. q_elbow [deg]")
    return match.group(1), (match.group(2) or "").strip()


def read_layout(path: str, robot: RobotModel,
                default_units: dict[str, str] | None = None, holdable: bool = False) -> Layout:
    """Read a trajectory file's header and check it against the robot's joints.

    Args:
        path: the .csv or .parquet file.
        robot: the model whose joints the columns name.
        default_units: units for columns without one in their header, by kind ("angle",
            "length", "time", "torque", "force"): {"angle": "deg"} reads q_ in deg, qd_
            in deg/s and qdd_ in deg/s².
        holdable: allow joints without a q_<joint> column (`Layout.absent`), unless the
            file has none of the joints.

    Raises:
        InputError: unreadable file, unknown, duplicated or missing columns, a unit of
            the wrong kind, no data rows.
    """
    format_of(path)
    info = input_status(path, "trajectory")
    if info.st_size > MAX_BYTES:
        raise InputError(f"{path}: the trajectory has {info.st_size} bytes, more than the "
                         f"{MAX_BYTES} robodyn reads")
    names, rows, exact = _columns_and_rows(path, info.st_size)
    if len(names) > MAX_COLUMNS:
        raise InputError(f"{path}: {len(names)} columns; robodyn reads at most {MAX_COLUMNS}")
    joints = {name: i for i, name in enumerate(robot.names)}
    mimics = {joint.name: joint for joint in robot.mimics}
    coupled: list[Coupled] = []
    columns: dict[tuple[str, int], str] = {}
    scale: dict[str, float] = {}
    time = None
    seen: dict[str, str] = {}
    ignored: list[str] = []
    whole = _whole_names(robot)
    for raw in names:
        base, unit = (raw, "") if raw in whole else _header(raw, path)
        if base in seen:
            raise InputError(f"{path}: columns '{one_line(seen[base])}' and '{one_line(raw)}' "
                             "both give " + base, "keep one of them")
        seen[base] = raw
        if base == "t":
            unit = unit or (default_units or {}).get("time", "")
            time, scale[raw] = raw, _factor(unit, units.TIME, raw, path)
            continue
        if base in _BASE_KIND:
            if not robot.floating:
                raise FloatingPoseError(f"{path}: column '{one_line(raw)}' is a floating base's "
                                        "pose, and the robot's base is fixed to the world",
                                        "add --base floating, or leave the base_ columns out",
                                        raw)
            columns[("base", BASE_COLUMNS.index(base))] = raw
            unit = unit or (default_units or {}).get(
                {units.LENGTH: "length", units.ANGLE: "angle"}.get(_BASE_KIND[base], ""), "")
            scale[raw] = _factor(unit, _BASE_KIND[base], raw, path)
            continue
        quantity, _, joint = base.partition("_")
        if _run_column(base, unit, raw, path, robot):
            ignored.append(raw)
            continue
        if quantity in _QUANTITY_KIND and joint in mimics:
            prismatic = mimics[joint].prismatic
            unit = unit or default_unit(default_units or {}, quantity, prismatic)
            scale[raw] = _factor(unit, _QUANTITY_KIND[quantity][int(prismatic)], raw, path)
            mimic = mimics[joint]
            driver = int(mimic.driver)  # type: ignore[arg-type]
            coupled.append(Coupled(quantity, raw, joint, robot.names[driver], driver,
                                   mimic.multiplier, mimic.offset))
            continue
        if quantity not in _QUANTITY_KIND or joint not in joints:
            raise _unknown_column(raw, base, path, robot)
        index = joints[joint]
        prismatic = robot.joints[index].prismatic
        kind = _QUANTITY_KIND[quantity][int(prismatic)]
        columns[(quantity, index)] = raw
        unit = unit or default_unit(default_units or {}, quantity, prismatic)
        scale[raw] = _factor(unit, kind, raw, path)
    absent = [name for i, name in enumerate(robot.names) if ("q", i) not in columns]
    if holdable and time is not None and len(absent) < len(robot.names):
        for i, name in enumerate(robot.names):
            if name in absent and any((p, i) in columns for p in ("qd", "qdd")):
                raise InputError(f"{path}: joint '{name}' has derivative columns but no "
                                 f"q_{name}", f"add q_{name}, or leave its qd_, qdd_ out")
        absent_joints = tuple(absent)
    else:
        absent_joints = ()
    missing = (["t"] if time is None else []) + [
        f"q_{name}" for name in absent if name not in absent_joints]
    if missing:
        raise InputError(f"{path}: missing column{'s' * (len(missing) > 1)} "
                         f"{', '.join(missing[:12])}", "the header needs t and q_<joint> "
                         "per joint")
    derived = tuple(f"{p}_{name}" for p in ("qd", "qdd") for i, name in enumerate(robot.names)
                    if (p, i) not in columns and name not in absent_joints)
    if _base_columns(columns, path):
        derived += ("base twist", "base acceleration")
    if exact:
        _check_rows(path, rows, derived)
    assert time is not None
    measured = tuple(name for i, name in enumerate(robot.names) if ("tau", i) in columns)
    return Layout(path, columns, time, scale, derived, rows, measured, tuple(ignored), exact,
                  absent_joints, tuple(coupled))


def _base_columns(columns: dict[tuple[str, int], str], path: str) -> bool:
    """Whether the base's pose is given; its columns must make whole groups."""
    given = [name for k, name in enumerate(BASE_COLUMNS) if ("base", k) in columns]
    groups = (BASE_POSITION, BASE_RPY, BASE_QUATERNION)
    for group in groups:
        present = [name for name in group if name in given]
        if present and len(present) < len(group):
            missing = [name for name in group if name not in present]
            raise InputError(f"{path}: base column{'s' * (len(missing) > 1)} "
                             f"{', '.join(missing)} missing beside {', '.join(present)}",
                             "give the base's position as base_x, base_y, base_z and its "
                             "orientation as base_roll, base_pitch, base_yaw or base_qx, "
                             "base_qy, base_qz, base_qw")
    if set(BASE_RPY) <= set(given) and set(BASE_QUATERNION) <= set(given):
        raise InputError(f"{path}: the base's orientation is given twice (roll, pitch, yaw "
                         "and a quaternion)", "keep one of them")
    return bool(given)


def _check_rows(path: str, rows: int, derived: tuple[str, ...]) -> None:
    """A trajectory needs data rows, and three to derive q̇ and q̈ from q(t)."""
    if rows == 0:
        raise InputError(f"{path}: the trajectory has a header but no data rows")
    if derived and rows < 3:
        raise InputError(f"{path}: {rows} rows are too few to derive {derived[0]} from q(t)",
                         "give at least 3 rows, or the qd_ and qdd_ columns")


def default_unit(defaults: dict[str, str], quantity: str, prismatic: bool) -> str:
    """The unit of a column without one: from the defaults by kind, "" for SI."""
    if quantity == "tau":
        return defaults.get("force" if prismatic else "torque", "")
    base = defaults.get("length" if prismatic else "angle", "")
    if not base:
        return ""
    return {"q": base, "qd": f"{base}/s", "qdd": f"{base}/s^2"}[quantity]


def _run_column(base: str, unit: str, raw: str, path: str, robot: RobotModel) -> bool:
    """Whether a column is one a simulate run adds (its unit checked if it has one)."""
    quantity, _, joint = base.partition("_")
    if base in ENERGY_COLUMNS:
        _factor(unit, units.ENERGY, raw, path)
        return True
    force = _CONTACT_FORCE.match(base)
    if force is not None and force.group(2) in robot.frame_names():
        _factor(unit, units.FORCE if force.group(1) == "f" else units.TORQUE, raw, path)
        return True
    if quantity in RUN_QUANTITY_KIND and joint in robot.names:
        prismatic = robot.joints[robot.names.index(joint)].prismatic
        _factor(unit, RUN_QUANTITY_KIND[quantity][int(prismatic)], raw, path)
        return True
    return False


def _unknown_column(raw: str, base: str, path: str, robot: RobotModel) -> InputError:
    """The error for a column that is none of the known ones, with the closest name."""
    expected = ([f"{p}_{name}" for p in (*_QUANTITY_KIND, *RUN_QUANTITY_KIND)
                 for name in robot.names] + list(ENERGY_COLUMNS))
    close = difflib.get_close_matches(base, expected, n=1)
    return InputError(
        f"{path}: unknown column '{one_line(raw)}'",
        (f"did you mean '{close[0]}'? " if close else "")
        + "expected t, then q_<joint>, qd_<joint>, qdd_<joint> and tau_<joint> (a measured "
        f"torque) for joints {', '.join(robot.names[:12])}"
        + (" …" if len(robot.names) > 12 else "")
        + " (a simulate run's qref_<joint>, energies and contact forces are read and "
        "ignored)" + ("; a floating base's pose: base_x, base_y, base_z and base_roll, "
                      "base_pitch, base_yaw or base_qx … base_qw" if robot.floating else ""))


def _factor(unit: str, kind: units.Kind, column: str, path: str) -> float:
    """The factor from a column's header unit to SI (1 without a unit)."""
    if not unit:
        return 1.0
    return units.to_si(1.0, unit, kind, f"{path}: column '{one_line(column)}'")


def _columns_and_rows(path: str, size: int) -> tuple[list[str], int, bool]:
    """The column names, the number of data rows and whether that number is exact.

    A Parquet file says; a CSV file is counted with its first column read as text (a
    quick pass of pyarrow's own parser), or, beyond COUNTED_BYTES, estimated from the
    rows of its first block.
    """
    import pyarrow as pa

    try:
        if path.lower().endswith(".parquet"):
            import pyarrow.parquet as pq

            metadata = pq.ParquetFile(arrow_source(path)).metadata
            rows = max(metadata.num_rows, sum(metadata.row_group(i).num_rows
                                              for i in range(metadata.num_row_groups)))
            _check_parquet_rows(path, rows, size)
            return list(metadata.schema.names), rows, True
        reader = _csv_reader(path, {})
        names = list(reader.schema.names)
        if size > COUNTED_BYTES:
            first = reader.read_next_batch() if names else None
            rows = 0 if first is None else first.num_rows
            return names, max(rows, round(rows * size / BLOCK_BYTES)), False
        rows = 0
        counter = _csv_reader(path, {names[0]: pa.string()}, names[:1]) if len(
            set(names)) == len(names) else reader
        for batch in counter:
            rows += batch.num_rows
        return names, rows, True
    except StopIteration:
        return names, 0, True
    except (pa.ArrowInvalid, pa.ArrowTypeError, OSError) as exc:
        raise InputError(f"{path}: cannot read the trajectory: "
                         f"{one_line(str(exc).splitlines()[0])}") from exc


def _check_parquet_rows(path: str, rows: int, size: int) -> None:
    """Refuse a Parquet file declaring more rows than MAX_ROWS, or than the larger of
    FREE_ROWS and ROWS_PER_BYTE a byte of its `size` [bytes] (see MAX_ROWS), before any
    row is read.

    Raises:
        InputError: naming the rows, the bytes and the bound.
    """
    allowed = min(MAX_ROWS, max(FREE_ROWS, ROWS_PER_BYTE * size))
    if rows <= allowed:
        return
    why = (f"robodyn reads at most {MAX_ROWS} rows" if allowed == MAX_ROWS else
           f"robodyn reads at most {allowed} rows from a Parquet file of this size (the "
           f"larger of {FREE_ROWS} and {ROWS_PER_BYTE} a byte: measured values take about "
           "a byte a row or more)")
    raise InputError(f"{path}: the Parquet file declares {rows} rows in {size} bytes; {why}",
                     "split the run into shorter files")


def _csv_reader(path: str, types: dict[str, pa.DataType], columns: list[str] | None = None
                ) -> pacsv.CSVStreamingReader:
    """pyarrow's streaming CSV reader, with the given columns typed (only `columns`, when
    given, converted)."""
    import pyarrow.csv as pacsv

    return pacsv.open_csv(
        arrow_source(path), read_options=pacsv.ReadOptions(block_size=BLOCK_BYTES),
        convert_options=pacsv.ConvertOptions(column_types=types, strings_can_be_null=True,
                                             include_columns=columns or []))


def _batches(layout: Layout) -> Iterator[pa.RecordBatch]:
    """The file's record batches, numeric columns read as float64."""
    import pyarrow as pa

    try:
        if layout.path.lower().endswith(".parquet"):
            import pyarrow.parquet as pq

            yield from pq.ParquetFile(arrow_source(layout.path)).iter_batches(
                batch_size=CHUNK_ROWS)
            return
        types = dict.fromkeys(layout.scale, pa.float64())
        try:
            yield from _csv_reader(layout.path, types)
        except pa.ArrowInvalid as exc:
            raise _bad_cell(layout, str(exc)) from exc
    except (pa.ArrowInvalid, pa.ArrowTypeError, OSError) as exc:
        raise InputError(f"{layout.path}: cannot read the trajectory: "
                         f"{one_line(str(exc).splitlines()[0])}") from exc


def _bad_cell(layout: Layout, message: str) -> InputError:
    """pyarrow's conversion error as a message naming the column and the value."""
    found = re.search(r"In CSV column #(\d+): .*?'(.*?)'", message)
    if found is None:
        return InputError(f"{layout.path}: cannot read the trajectory: "
                          f"{one_line(message.splitlines()[0])}")
    names = _csv_reader(layout.path, {}).schema.names
    column = names[int(found.group(1))]
    return InputError(f"{layout.path}: column '{one_line(column)}': "
                      f"'{one_line(found.group(2))}' is not a number")


def _numeric(batch: pa.Table, name: str, layout: Layout, first_row: int) -> np.ndarray:
    """One column of a batch as SI float64, naming the first row that is not finite."""
    import pyarrow as pa

    data = batch.column(name)
    if not (pa.types.is_floating(data.type) or pa.types.is_integer(data.type)):
        raise InputError(f"{layout.path}: column '{one_line(name)}' holds {data.type}, "
                         "not numbers")
    values = np.asarray(data.to_numpy(zero_copy_only=False), dtype=float)
    if layout.scale[name] != 1.0:
        values = values * layout.scale[name]
    finite = np.isfinite(values)
    if not finite.all():
        bad = int(np.argmin(finite))
        raise InputError(f"{layout.path}: data row {first_row + bad + 1}, column "
                         f"'{one_line(name)}': the value is missing or not finite")
    return values


def _grouped(batches: Iterator[pa.RecordBatch]) -> Iterator[pa.Table]:
    """The batches as tables of at least CHUNK_ROWS rows (the last may have fewer)."""
    import pyarrow as pa

    held, rows = [], 0
    for batch in batches:
        if batch.num_rows:
            held.append(batch)
            rows += batch.num_rows
        if rows >= CHUNK_ROWS:
            yield pa.Table.from_batches(held)
            held, rows = [], 0
    if held:
        yield pa.Table.from_batches(held)


def _raw_chunks(layout: Layout, n: int, continuous: np.ndarray
                ) -> Iterator[tuple[np.ndarray, dict[str, np.ndarray]]]:
    """(t, {"q": …, "qd": … or absent, …}) per chunk of rows, SI, t checked to increase,
    continuous joints' angles counting turns across wraps (`runs.turns`; across chunks
    too); the number of rows is checked at the end when it was only estimated."""
    first_row, last_t = 0, -np.inf
    last_quaternion: np.ndarray | None = None
    last_q: np.ndarray | None = None
    for batch in _grouped(_batches(layout)):
        t = _numeric(batch, layout.time, layout, first_row)
        _check_times(layout.path, t, first_row, last_t)
        arrays = {}
        for quantity in QUANTITIES:
            present = [(quantity, i) in layout.columns for i in range(n)]
            if any(present):
                arrays[quantity] = np.column_stack([
                    _numeric(batch, layout.columns[(quantity, i)], layout, first_row)
                    if present[i] else np.full(batch.num_rows, np.nan if quantity != "q"
                                               else 0.0) for i in range(n)])
        arrays.setdefault("q", np.empty((batch.num_rows, n)))  # a robot with no joints
        _check_coupled(batch, layout, arrays, t, first_row)
        arrays["q"], _ = count_turns(arrays["q"], continuous, last_q)
        last_q = arrays["q"][-1] if len(t) else last_q
        if any(key[0] == "base" for key in layout.columns):
            arrays["base"], last_quaternion = _base_poses(batch, layout, first_row,
                                                          last_quaternion)
        yield t, arrays
        first_row += batch.num_rows
        last_t = t[-1]
    if not layout.exact:
        _check_rows(layout.path, first_row, layout.derived)


def _check_coupled(batch: pa.Table, layout: Layout, arrays: dict[str, np.ndarray],
                   t: np.ndarray, first_row: int) -> None:
    """Refuse a mimic joint's q, q̇ or q̈ column off its coupling with its leader,
    q = multiplier · q_leader + offset (where the leader's value is given; τ unchecked).

    Raises:
        InputError: naming the row, its t, the joint, its value and the coupled one.
    """
    for mimic in layout.coupled:
        if mimic.quantity not in arrays or mimic.quantity == "tau":
            continue
        values = _numeric(batch, mimic.column, layout, first_row)
        offset = mimic.offset if mimic.quantity == "q" else 0.0
        expected = mimic.multiplier * arrays[mimic.quantity][:, mimic.driver] + offset
        bad = off_coupling(values, expected)
        if bad is not None:
            raise InputError(
                f"{layout.path}: data row {first_row + bad + 1} (t = {t[bad]:g} s), mimic "
                f"joint '{mimic.joint}': {mimic.column} = {values[bad]:g}, but its coupling "
                f"gives {expected[bad]:g} ({mimic.multiplier:g} × {mimic.quantity}_"
                f"{mimic.leader} + {offset:g})",
                "a mimic joint follows its leader: fix the column, or leave it out")


def off_coupling(values: np.ndarray, expected: np.ndarray) -> int | None:
    """The first sample of a mimic joint's recorded values off what its coupling gives
    (by more than `MIMIC_TOLERANCE` × (1 + |expected|); a missing value, NaN, is not off),
    or None: the one rule of tables, bags and streams."""
    with np.errstate(invalid="ignore"):
        off = np.abs(values - expected) > MIMIC_TOLERANCE * (1 + np.abs(expected))
    return int(np.argmax(off)) if off.any() else None


def _check_times(path: str, t: np.ndarray, first_row: int, last_t: float) -> None:
    """Refuse a time beyond ±MAX_TIME, or one not at least MIN_STEP after the row before
    (`last_t`: the last time of the chunk before, −inf for the first): such steps make
    the derivatives' divisions overflow.

    Raises:
        InputError: naming the row and its t.
    """
    beyond = ~(np.abs(t) <= MAX_TIME)
    if beyond.any():
        bad = int(np.argmax(beyond))
        raise InputError(f"{path}: data row {first_row + bad + 1}: t = {t[bad]:g} s is "
                         + ("not a number" if np.isnan(t[bad]) else f"beyond ±{MAX_TIME:g} s"),
                         "give t in seconds from the start of the run")
    steps = np.diff(t, prepend=last_t)
    if (steps <= 0).any():
        bad = int(np.argmax(steps <= 0))
        raise InputError(f"{path}: data row {first_row + bad + 1}: t = "
                         f"{t[bad]:g} s does not increase")
    if (steps < MIN_STEP).any():
        bad = int(np.argmax(steps < MIN_STEP))
        before = t[bad - 1] if bad else last_t
        raise InputError(f"{path}: data row {first_row + bad + 1}: t = {t[bad]:g} s is less "
                         f"than {MIN_STEP:g} s after the row before (t = {before:g} s)",
                         "is t in seconds? rows this close make derivatives overflow")


def _base_poses(batch: pa.Table, layout: Layout, first_row: int, previous: np.ndarray | None
                ) -> tuple[np.ndarray, np.ndarray]:
    """The base's poses (N, 7): x y z and a unit quaternion x y z w, each quaternion the
    sign of the one before (q and −q are one rotation; derivatives need the continuous
    one); and the last quaternion, for the next batch."""
    rows = batch.num_rows

    def values(k: int) -> np.ndarray:
        name = layout.columns.get(("base", k))
        return np.zeros(rows) if name is None else _numeric(batch, name, layout, first_row)

    position = np.column_stack([values(k) for k in range(3)])
    if ("base", 6) in layout.columns:
        quaternion = np.column_stack([values(k) for k in range(6, 10)])
        with np.errstate(over="ignore"):
            norm = np.linalg.norm(quaternion, axis=1)
        bad = (norm < 0.9) | (norm > 1.1)
        if bad.any():
            row = int(np.argmax(bad))
            raise InputError(f"{layout.path}: data row {first_row + row + 1}: the base "
                             f"quaternion has length {norm[row]:g}, not 1",
                             "give base_qx … base_qw of a rotation")
        quaternion = quaternion / norm[:, None]
    elif ("base", 3) in layout.columns:
        quaternion = quaternions_from_rpy(np.column_stack([values(k) for k in range(3, 6)]))
    else:
        quaternion = np.tile([0.0, 0.0, 0.0, 1.0], (rows, 1))
    before = np.concatenate([[quaternion[0] if previous is None else previous],
                             quaternion[:-1]])
    flips = np.cumprod(np.where(np.einsum("ij,ij->i", quaternion, before) < 0, -1.0, 1.0))
    quaternion = quaternion * flips[:, None]
    return np.column_stack([position, quaternion]), quaternion[-1]


def read_chunks(layout: Layout, robot: RobotModel,
                how: Derivation | None = None) -> Iterator[Chunk]:
    """The trajectory in chunks of SI rows, missing derivatives derived (see
    `open_chunks`)."""
    return open_chunks(layout, robot, how)[1]


def open_chunks(layout: Layout, robot: RobotModel, how: Derivation | None = None
                ) -> tuple[Derivation, Iterator[Chunk]]:
    """The derivation used and the trajectory's chunks of SI rows.

    Args:
        layout: the file's layout (`read_layout`).
        robot: the model.
        how: how to derive missing derivatives (default numpy.gradient); a Savitzky–Golay
            window's sample count is fixed from the first `WINDOW_PROBE` steps; "auto"
            chooses from the first rows (`runs.window_choice`).

    Raises:
        InputError: bad rows, or fewer rows than a Savitzky–Golay window.
    """
    how = how or Derivation()
    pieces = _raw_chunks(layout, len(robot.joints),
                         np.array([j.type == "continuous" for j in robot.joints], dtype=bool))
    if layout.derived and how.method != "gradient":
        pieces, how = _fixed(layout, pieces, how, robot)
    elif how.method == "auto":  # nothing to derive (held joints' rates are 0)
        how = Derivation("gradient", choice="every derivative is in the file")
    return how, derived_chunks(pieces, how)


def _fixed(layout: Layout, pieces: Iterator[Piece], how: Derivation, robot: RobotModel
           ) -> tuple[Iterator[Piece], Derivation]:
    """The window's sample count from the first rows (which are then replayed); for
    "auto", the derivation itself, chosen from the first `PROBE_ROWS` rows."""
    head: list[Piece] = []
    whole = True  # whether the head holds every row
    probe = PROBE_ROWS if how.method == "auto" else WINDOW_PROBE
    for piece in pieces:
        head.append(piece)
        if sum(len(t) for t, _ in head) > probe:
            whole = False
            break
    if head:
        t, arrays = concatenate(head)
        how = resolve(how, t, arrays["q"], arrays.get("qd"), "table",
                      np.array([not j.prismatic for j in robot.joints]))
    rows = sum(len(t) for t, _ in head) if whole else layout.rows
    if rows < how.samples:
        raise InputError(f"{layout.path}: {rows} rows are fewer than the "
                         f"Savitzky–Golay window of {how.samples} samples ({how.window:g} s)",
                         "give a shorter --smooth window, or --smooth off")
    return itertools.chain(head, pieces), how
