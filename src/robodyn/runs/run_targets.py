"""The positions a simulate run aimed at: t, q_<joint> and qref_<joint> of a run file.

`robodyn simulate -o RUN` writes the controller's desired positions as `qref_<joint>`
beside q_<joint> (when it has a target or a reference); `runs.tables` knows those
columns and leaves them out of inverse dynamics. A report reads them here, chunk by
chunk (pyarrow's streaming readers: bounded memory at any length), to plot q(t)
against its target. Values are SI (s; rad or m), header units ("qref_elbow [deg]")
converted as `runs.tables` converts them.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import TYPE_CHECKING, NamedTuple

import numpy as np

from robodyn.errors import InputError, one_line
from robodyn.model import RobotModel
from robodyn.runs.formats import arrow_source
from robodyn.runs.tables import read_layout
from robodyn.values import units

if TYPE_CHECKING:
    import pyarrow as pa

CHUNK_ROWS = 16_384
_HEADER = re.compile(r"^\s*([^\[\]]*?)\s*(?:\[([^\[\]]*)\])?\s*$")


class Targets(NamedTuple):
    """Where a run file's positions and targets are.

    Attributes:
        path: the .csv or .parquet file.
        time: the column of t; q, qref: per joint, its column (None for a joint
            without a qref_ column).
        scale: per column, the factor to SI.
    """

    path: str
    time: str
    q: list[str]
    qref: list[str | None]
    scale: dict[str, float]


def find_targets(path: str, robot: RobotModel) -> Targets | None:
    """The columns of a run file's t, q and qref, or None when it has no qref_ column
    (or is not a table: a bag, joint states on stdin).

    Raises:
        InputError: the file cannot be read as a trajectory of the robot.
    """
    if not path.lower().endswith((".csv", ".parquet")):
        return None
    layout = read_layout(path, robot, holdable=True)
    if layout.absent:
        return None  # not a simulate run: those give every joint
    refs: dict[str, tuple[str, float]] = {}
    for raw in layout.ignored:
        base, unit = _split(raw)
        quantity, _, joint = base.partition("_")
        if quantity == "qref" and joint in robot.names:
            prismatic = robot.joints[robot.names.index(joint)].prismatic
            kind = units.LENGTH if prismatic else units.ANGLE
            refs[joint] = (raw, units.to_si(1.0, unit, kind, f"{path}: column "
                                            f"'{one_line(raw)}'") if unit else 1.0)
    if not refs:
        return None
    n = len(robot.names)
    q = [layout.columns[("q", i)] for i in range(n)]
    qref = [refs[name][0] if name in refs else None for name in robot.names]
    scale = {name: layout.scale[name] for name in (layout.time, *q)}
    scale.update(refs.values())
    return Targets(path, layout.time, q, qref, scale)


def _split(name: str) -> tuple[str, str]:
    """'qref_elbow [deg]' → ('qref_elbow', 'deg')."""
    match = _HEADER.match(name)
    if match is None:
        return name, ""
    return match.group(1), (match.group(2) or "").strip()


def read_targets(targets: Targets) -> Iterator[tuple[np.ndarray, np.ndarray, np.ndarray]]:
    """(t [s], q (N, n), qref (N, n)) per chunk of rows, SI; NaN for a joint without a
    target (and for a missing cell)."""
    wanted = [targets.time, *targets.q, *(c for c in targets.qref if c is not None)]
    for batch in _batches(targets.path, wanted):
        rows = batch.num_rows
        q = np.column_stack([_values(batch, c, targets) for c in targets.q])
        qref = np.column_stack([np.full(rows, np.nan) if c is None else
                                _values(batch, c, targets) for c in targets.qref])
        yield _values(batch, targets.time, targets), q, qref


def _values(batch: pa.RecordBatch, name: str, targets: Targets) -> np.ndarray:
    """One column of a batch, SI."""
    data = batch.column(name).to_numpy(zero_copy_only=False)
    return np.asarray(data, dtype=float) * targets.scale[name]


def _batches(path: str, columns: list[str]) -> Iterator[pa.RecordBatch]:
    """The file's record batches of `columns`, as float64."""
    import pyarrow as pa

    try:
        if path.lower().endswith(".parquet"):
            import pyarrow.parquet as pq

            yield from pq.ParquetFile(arrow_source(path)).iter_batches(batch_size=CHUNK_ROWS,
                                                          columns=columns)
            return
        import pyarrow.csv as pacsv

        yield from pacsv.open_csv(arrow_source(path), convert_options=pacsv.ConvertOptions(
            column_types=dict.fromkeys(columns, pa.float64()), include_columns=columns))
    except (pa.ArrowInvalid, pa.ArrowTypeError, OSError) as exc:
        raise InputError(f"{path}: cannot read the run's targets: "
                         f"{one_line(str(exc).splitlines()[0])}") from exc
