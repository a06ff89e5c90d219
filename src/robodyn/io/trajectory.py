"""Trajectories: reading q(t) files in chunks, deriving missing derivatives, writing τ(t).

A trajectory is a table with a column `t` and, per joint, `q_<joint>` and optionally
`qd_<joint>`, `qdd_<joint>`. Values are SI (s; rad or m, per second, per second squared)
unless a header names a unit: `t [ms]`, `q_elbow [deg]`, `qd_elbow [deg/s]`. CSV and
Parquet are read and written with pyarrow, chunk by chunk, so memory stays bounded at
any length; missing derivatives are second-order finite differences (`numpy.gradient`,
uneven steps allowed), computed on overlapping windows so that every row gets exactly
the value a whole-file gradient gives.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from robodyn.errors import InputError, one_line
from robodyn.inputs import units
from robodyn.model import RobotModel

FORMATS = (".csv", ".parquet")
MAX_BYTES = 4 * 1024**3  # a trajectory file robodyn reads at most (streamed)
MAX_COLUMNS = 10_000
CHUNK_ROWS = 65_536
CONTEXT = 3  # rows of context either side of a window: enough for q → qd → qdd at edges
_HEADER = re.compile(r"^\s*([^\[\]]*?)\s*(?:\[([^\[\]]*)\])?\s*$")
_QUANTITY_KIND = {"q": (units.ANGLE, units.LENGTH),
                  "qd": (units.ANGULAR_VELOCITY, units.VELOCITY),
                  "qdd": (units.ANGULAR_ACCELERATION, units.ACCELERATION)}
#: Per-joint columns a simulate run adds (applied τ, the controller's desired q): known,
#: their units checked, and not used as inputs.
RUN_QUANTITY_KIND = {"tau": (units.TORQUE, units.FORCE), "qref": (units.ANGLE, units.LENGTH)}
#: The energy columns of a simulate run [J], likewise known and not used as inputs.
ENERGY_COLUMNS = ("kinetic_energy", "potential_energy", "total_energy")


@dataclass(frozen=True)
class Chunk:
    """Consecutive rows of a trajectory, SI.

    Attributes:
        t: times [s], shape (N,).
        q, qd, qdd: shape (N, n_joints), per joint.
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray


@dataclass(frozen=True)
class Layout:
    """How a trajectory file's columns map onto a robot's joints.

    Attributes:
        path: the file.
        columns: per (quantity, joint index), the file's column name.
        scale: per file column, the factor to SI.
        derived: the derivative columns computed from q(t) ("qd_elbow", …).
        rows: the number of data rows.
        ignored: known columns that are not inputs (a simulate run's tau_<joint>,
            qref_<joint> and energies).
    """

    path: str
    columns: dict[tuple[str, int], str]
    time: str
    scale: dict[str, float]
    derived: tuple[str, ...]
    rows: int
    ignored: tuple[str, ...] = ()


def _format_of(path: str) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise InputError(f"{path}: unknown trajectory format '{suffix}'",
                         f"use {' or '.join(FORMATS)}")
    return suffix


def _header(name: str, path: str) -> tuple[str, str]:
    """'q_elbow [deg]' → ('q_elbow', 'deg')."""
    match = _HEADER.match(name)
    if match is None or not match.group(1):
        raise InputError(f"{path}: column '{one_line(name)}' is not a name with an optional "
                         "[unit]", "write e.g. q_elbow [deg]")
    return match.group(1), (match.group(2) or "").strip()


def read_layout(path: str, robot: RobotModel) -> Layout:
    """Read a trajectory file's header and check it against the robot's joints.

    Raises:
        InputError: unreadable file, unknown, duplicated or missing columns, a unit of
            the wrong kind, no data rows.
    """
    from robodyn.io.files import input_status

    _format_of(path)
    info = input_status(path, "trajectory")
    if info.st_size > MAX_BYTES:
        raise InputError(f"{path}: the trajectory has {info.st_size} bytes, more than the "
                         f"{MAX_BYTES} robodyn reads")
    names, rows = _columns_and_rows(path)
    if len(names) > MAX_COLUMNS:
        raise InputError(f"{path}: {len(names)} columns; robodyn reads at most {MAX_COLUMNS}")
    joints = {name: i for i, name in enumerate(robot.names)}
    columns: dict[tuple[str, int], str] = {}
    scale: dict[str, float] = {}
    time = None
    seen: dict[str, str] = {}
    ignored: list[str] = []
    for raw in names:
        base, unit = _header(raw, path)
        if base in seen:
            raise InputError(f"{path}: columns '{one_line(seen[base])}' and '{one_line(raw)}' "
                             "both give " + base, "keep one of them")
        seen[base] = raw
        if base == "t":
            time, scale[raw] = raw, _factor(unit, units.TIME, raw, path)
            continue
        quantity, _, joint = base.partition("_")
        if _run_column(base, unit, raw, path, robot):
            ignored.append(raw)
            continue
        if quantity not in _QUANTITY_KIND or joint not in joints:
            raise _unknown_column(raw, base, path, robot)
        index = joints[joint]
        kind = _QUANTITY_KIND[quantity][int(robot.joints[index].prismatic)]
        columns[(quantity, index)] = raw
        scale[raw] = _factor(unit, kind, raw, path)
    missing = (["t"] if time is None else []) + [
        f"q_{name}" for i, name in enumerate(robot.names) if ("q", i) not in columns]
    if missing:
        raise InputError(f"{path}: missing column{'s' * (len(missing) > 1)} "
                         f"{', '.join(missing[:12])}", "the header needs t and q_<joint> "
                         "per joint")
    derived = tuple(f"{p}_{name}" for p in ("qd", "qdd") for i, name in enumerate(robot.names)
                    if (p, i) not in columns)
    if rows == 0:
        raise InputError(f"{path}: the trajectory has a header but no data rows")
    if derived and rows < 3:
        raise InputError(f"{path}: {rows} rows are too few to derive {derived[0]} from q(t)",
                         "give at least 3 rows, or the qd_ and qdd_ columns")
    assert time is not None
    return Layout(path, columns, time, scale, derived, rows, tuple(ignored))


def _run_column(base: str, unit: str, raw: str, path: str, robot: RobotModel) -> bool:
    """Whether a column is one a simulate run adds (its unit checked if it has one)."""
    quantity, _, joint = base.partition("_")
    if base in ENERGY_COLUMNS:
        _factor(unit, units.ENERGY, raw, path)
        return True
    if quantity in RUN_QUANTITY_KIND and joint in robot.names:
        prismatic = robot.joints[robot.names.index(joint)].prismatic
        _factor(unit, RUN_QUANTITY_KIND[quantity][int(prismatic)], raw, path)
        return True
    return False


def _unknown_column(raw: str, base: str, path: str, robot: RobotModel) -> InputError:
    """The error for a column that is none of the known ones, with the closest name."""
    import difflib

    expected = ([f"{p}_{name}" for p in (*_QUANTITY_KIND, *RUN_QUANTITY_KIND)
                 for name in robot.names] + list(ENERGY_COLUMNS))
    close = difflib.get_close_matches(base, expected, n=1)
    return InputError(
        f"{path}: unknown column '{one_line(raw)}'",
        (f"did you mean '{close[0]}'? " if close else "")
        + "expected t, then q_<joint>, qd_<joint>, qdd_<joint> for joints "
        f"{', '.join(robot.names[:12])}" + (" …" if len(robot.names) > 12 else "")
        + " (a simulate run's tau_<joint>, qref_<joint> and energies are read and ignored)")


def _factor(unit: str, kind: units.Kind, column: str, path: str) -> float:
    """The factor from a column's header unit to SI (1 without a unit)."""
    if not unit:
        return 1.0
    return units.to_si(1.0, unit, kind, f"{path}: column '{one_line(column)}'")


def _columns_and_rows(path: str) -> tuple[list[str], int]:
    """The column names and the number of data rows, reading the file once, streamed."""
    import pyarrow as pa

    try:
        if path.lower().endswith(".parquet"):
            import pyarrow.parquet as pq

            metadata = pq.ParquetFile(path).metadata
            return list(metadata.schema.names), metadata.num_rows
        rows = 0
        reader = _csv_reader(path, {})
        for batch in reader:
            rows += batch.num_rows
        return list(reader.schema.names), rows
    except (pa.ArrowInvalid, pa.ArrowTypeError, OSError) as exc:
        raise InputError(f"{path}: cannot read the trajectory: "
                         f"{one_line(str(exc).splitlines()[0])}") from exc


def _csv_reader(path: str, types: dict[str, Any]) -> Any:
    """pyarrow's streaming CSV reader, with the given columns typed."""
    import pyarrow.csv as pacsv

    return pacsv.open_csv(
        path, read_options=pacsv.ReadOptions(block_size=1 << 22),
        convert_options=pacsv.ConvertOptions(column_types=types, strings_can_be_null=True))


def _batches(layout: Layout) -> Iterator[Any]:
    """The file's record batches, numeric columns read as float64."""
    import pyarrow as pa

    try:
        if layout.path.lower().endswith(".parquet"):
            import pyarrow.parquet as pq

            yield from pq.ParquetFile(layout.path).iter_batches(batch_size=CHUNK_ROWS)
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
    names = _columns_and_rows(layout.path)[0]
    column = names[int(found.group(1))]
    return InputError(f"{layout.path}: column '{one_line(column)}': "
                      f"'{one_line(found.group(2))}' is not a number")


def _numeric(batch: Any, name: str, layout: Layout, first_row: int) -> np.ndarray:
    """One column of a batch as SI float64, naming the first row that is not finite."""
    import pyarrow as pa

    data = batch.column(name)
    if not (pa.types.is_floating(data.type) or pa.types.is_integer(data.type)):
        raise InputError(f"{layout.path}: column '{one_line(name)}' holds {data.type}, not "
                         "numbers")
    values = np.asarray(data.to_numpy(zero_copy_only=False), dtype=float)
    if layout.scale[name] != 1.0:
        values = values * layout.scale[name]
    finite = np.isfinite(values)
    if not finite.all():
        bad = int(np.argmin(finite))
        raise InputError(f"{layout.path}: data row {first_row + bad + 1}, column "
                         f"'{one_line(name)}': the value is missing or not finite")
    return values


def _raw_chunks(layout: Layout, n: int) -> Iterator[tuple[np.ndarray, dict[str, np.ndarray]]]:
    """(t, {"q": …, "qd": … or absent, …}) per batch, SI, t checked to increase."""
    first_row, last_t = 0, -np.inf
    for batch in _batches(layout):
        if batch.num_rows == 0:
            continue
        t = _numeric(batch, layout.time, layout, first_row)
        steps = np.diff(np.concatenate([[last_t], t]))
        if (steps <= 0).any():
            bad = int(np.argmax(steps <= 0))
            raise InputError(f"{layout.path}: data row {first_row + bad + 1}: t = "
                             f"{t[bad]:g} s does not increase")
        arrays = {}
        for quantity in ("q", "qd", "qdd"):
            present = [(quantity, i) in layout.columns for i in range(n)]
            if any(present):
                arrays[quantity] = np.column_stack([
                    _numeric(batch, layout.columns[(quantity, i)], layout, first_row)
                    if present[i] else np.full(batch.num_rows, np.nan) for i in range(n)])
        yield t, arrays
        first_row += batch.num_rows
        last_t = t[-1]


def read_chunks(layout: Layout, robot: RobotModel) -> Iterator[Chunk]:
    """The trajectory in chunks of SI rows, missing derivatives derived.

    Derivatives are computed on windows with `CONTEXT` rows of the neighbouring chunks
    either side, so each row's value equals that of `numpy.gradient` over the whole file.
    """
    n = len(robot.joints)
    pending: list[tuple[np.ndarray, dict[str, np.ndarray]]] = []
    previous: tuple[np.ndarray, dict[str, np.ndarray]] | None = None
    for piece in _regrouped(_raw_chunks(layout, n)):
        pending.append(piece)
        if len(pending) == 2:
            yield _window(previous, pending[0], pending[1])
            previous = pending.pop(0)
    if pending:
        yield _window(previous, pending[0], None)


def _regrouped(chunks: Iterator[tuple[np.ndarray, dict]]) -> Iterator[tuple[np.ndarray, dict]]:
    """Chunks of at least CONTEXT rows (small batches merged), so windows can overlap."""
    held: list[tuple[np.ndarray, dict]] = []
    for chunk in chunks:
        held.append(chunk)
        if sum(len(t) for t, _ in held) >= max(CONTEXT, 1):
            yield _concatenate(held)
            held = []
    if held:
        yield _concatenate(held)


def _concatenate(parts: list[tuple[np.ndarray, dict]]) -> tuple[np.ndarray, dict]:
    if len(parts) == 1:
        return parts[0]
    t = np.concatenate([p[0] for p in parts])
    return t, {key: np.concatenate([p[1][key] for p in parts]) for key in parts[0][1]}


def _window(before: tuple | None, core: tuple, after: tuple | None) -> Chunk:
    """The core chunk's rows, derivatives computed with the neighbours' context rows."""
    t, arrays = core
    need = [key for key in ("qd", "qdd") if key not in arrays or np.isnan(arrays[key]).any()]
    if not need:
        return Chunk(t, arrays["q"], arrays["qd"], arrays["qdd"])
    left = 0 if before is None else CONTEXT
    parts = ([] if before is None else [_tail(before, CONTEXT)]) + [core] + (
        [] if after is None else [_head(after, CONTEXT)])
    window_t, window = _concatenate(parts)
    core_rows = slice(left, left + len(t))
    qd = _fill(window.get("qd"), window["q"], window_t)
    qdd = _fill(window.get("qdd"), qd, window_t)
    return Chunk(t, arrays["q"], qd[core_rows], qdd[core_rows])


def _tail(chunk: tuple, count: int) -> tuple:
    t, arrays = chunk
    return t[-count:], {key: value[-count:] for key, value in arrays.items()}


def _head(chunk: tuple, count: int) -> tuple:
    t, arrays = chunk
    return t[:count], {key: value[:count] for key, value in arrays.items()}


def _fill(given: np.ndarray | None, base: np.ndarray, t: np.ndarray) -> np.ndarray:
    """Given columns where present (not NaN), else the time derivative of `base`."""
    if given is not None and not np.isnan(given).any():
        return given
    gradient = np.gradient(base, t, axis=0, edge_order=2)
    if given is None:
        return gradient
    return np.where(np.isnan(given), gradient, given)


class TorqueWriter:
    """Writes `t, tau_<joint>…` chunk by chunk to a CSV or Parquet file (or CSV stdout).

    The file appears only when `close()` succeeds (atomically); `abort()` leaves nothing.
    """

    def __init__(self, path: str, names: list[str], inputs: list[str]) -> None:
        import pyarrow as pa

        from robodyn.io.files import atomic_path

        self.path = path
        self.schema = pa.schema([("t", pa.float64())] + [(f"tau_{n}", pa.float64())
                                                        for n in names])
        self._stdout = path == "-"
        self._target = None if self._stdout else atomic_path(path, inputs)
        if not self._stdout:
            _format_of(path)
        self._writer: Any = None
        self._sink: Any = None

    def __enter__(self) -> TorqueWriter:
        import sys

        import pyarrow.csv as pacsv

        if self._stdout:
            self._writer = pacsv.CSVWriter(sys.stdout.buffer, self.schema)
            return self
        assert self._target is not None
        temporary = self._target.__enter__()
        if self.path.lower().endswith(".parquet"):
            import pyarrow.parquet as pq

            self._writer = pq.ParquetWriter(temporary, self.schema)
        else:
            self._writer = pacsv.CSVWriter(temporary, self.schema)
        return self

    def write(self, t: np.ndarray, tau: np.ndarray) -> None:
        """Append rows: times [s] and torques (N, n) [N·m] or [N]."""
        import pyarrow as pa

        arrays = [pa.array(t)] + [pa.array(tau[:, i]) for i in range(tau.shape[1])]
        self._writer.write(pa.RecordBatch.from_arrays(arrays, schema=self.schema))

    def __exit__(self, kind: Any, error: Any, trace: Any) -> None:
        import sys

        self._writer.close()
        if self._stdout:
            sys.stdout.buffer.flush()
            return
        assert self._target is not None
        self._target.__exit__(kind, error, trace)
