"""Trajectories: reading q(t) files, deriving missing derivatives, writing τ(t), summaries.

A trajectory is a table with a column `t` [s] and, per joint, `q_<joint>` and optionally
`qd_<joint>`, `qdd_<joint>` (SI: rad or m, per second, per second squared). CSV and
Parquet are read and written with pyarrow, whose readers are multi-threaded and far
faster than Python's.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from robodyn import units
from robodyn.errors import InputError
from robodyn.files import write_with
from robodyn.model import RobotModel
from robodyn.results import Result, column

FORMATS = (".csv", ".parquet")


@dataclass(frozen=True)
class Trajectory:
    """Joint states over time.

    Attributes:
        t: times [s], shape (N,), strictly increasing.
        q, qd, qdd: shape (N, n_joints), SI per joint.
        derived: names of the derivative columns computed from q(t) ("qd_elbow", …).
    """

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray
    derived: tuple[str, ...]


def _format_of(path: str) -> str:
    suffix = Path(path).suffix.lower()
    if suffix not in FORMATS:
        raise InputError(f"{path}: unknown trajectory format '{suffix}'",
                         f"use {' or '.join(FORMATS)}")
    return suffix


def _read_table(path: str, numeric: list[str]) -> Any:
    """Read a CSV or Parquet file into a pyarrow Table.

    CSV columns named in `numeric` are parsed as float64 directly; if a cell is not a
    number the file is read again untyped, so the caller can name the row and column.
    """
    import pyarrow as pa

    suffix = _format_of(path)
    if not Path(path).is_file():
        raise InputError(f"{path}: no such file")
    try:
        if suffix == ".csv":
            import pyarrow.csv as pacsv

            types = pacsv.ConvertOptions(column_types=dict.fromkeys(numeric, pa.float64()))
            try:
                return pacsv.read_csv(path, convert_options=types)
            except pa.ArrowInvalid:
                return pacsv.read_csv(path)
        import pyarrow.parquet as pq

        return pq.read_table(path)
    except (pa.ArrowInvalid, pa.ArrowTypeError, OSError) as exc:
        message = str(exc).splitlines()[0]
        raise InputError(f"{path}: cannot read the trajectory: {message}") from exc


def _numeric(table: Any, name: str, path: str) -> np.ndarray:
    """One column as float64, naming the first row that is not a finite number."""
    import pyarrow as pa

    data = table.column(name)
    if not (pa.types.is_floating(data.type) or pa.types.is_integer(data.type)):
        values = data.to_pylist()
        bad = next((i for i, v in enumerate(values) if _not_number(v)), 0)
        shown = "an empty cell" if values[bad] is None else repr(values[bad])
        raise InputError(f"{path}: data row {bad + 1}, column '{name}': {shown} is not a number")
    values = np.asarray(data.to_numpy(zero_copy_only=False), dtype=float)
    finite = np.isfinite(values)
    if not finite.all():
        bad = int(np.argmin(finite))
        raise InputError(f"{path}: data row {bad + 1}, column '{name}': the value is missing "
                         "or not finite")
    return values


def _not_number(value: Any) -> bool:
    """Whether a cell cannot be read as a number."""
    try:
        float(value)
    except (TypeError, ValueError):
        return True
    return False


def read_trajectory(path: str, robot: RobotModel) -> Trajectory:
    """Read a trajectory for a robot's joints, deriving missing qd and qdd from q(t).

    Derivatives are second-order finite differences (`numpy.gradient`, uneven steps
    allowed); qdd is derived from qd, given or derived.

    Raises:
        InputError: unreadable file, missing or unknown columns, values that are not
            finite numbers, times that do not increase, too few rows.
    """
    names = robot.names
    expected = ["t"] + [f"{p}_{n}" for p in ("q", "qd", "qdd") for n in names]
    table = _read_table(path, expected)
    columns = table.column_names
    unknown = [c for c in columns if c not in expected]
    if unknown:
        raise InputError(f"{path}: unknown column '{unknown[0]}'",
                         f"expected t, then q_<joint>, qd_<joint>, qdd_<joint> for "
                         f"joints {', '.join(names)}")
    missing = [c for c in ["t"] + [f"q_{n}" for n in names] if c not in columns]
    if missing:
        raise InputError(f"{path}: missing column{'s' if len(missing) > 1 else ''} "
                         f"{', '.join(missing)}", "the header needs t and q_<joint> per joint")
    count = table.num_rows
    t = _numeric(table, "t", path)
    steps = np.diff(t)
    if (steps <= 0).any():
        bad = int(np.argmax(steps <= 0)) + 1
        raise InputError(f"{path}: data row {bad + 1}: t = {t[bad]:g} s does not increase")
    q = np.column_stack([_numeric(table, f"q_{n}", path) for n in names])
    derived = [f"{p}_{n}" for p in ("qd", "qdd") for n in names if f"{p}_{n}" not in columns]
    if derived and count < 3:
        raise InputError(f"{path}: {count} rows are too few to derive {derived[0]} from q(t)",
                         "give at least 3 rows, or the qd_ and qdd_ columns")
    qd = _derivative(table, "qd", names, q, t, path)
    qdd = _derivative(table, "qdd", names, qd, t, path)
    return Trajectory(t, q, qd, qdd, tuple(derived))


def _derivative(table: Any, prefix: str, names: list[str], base: np.ndarray, t: np.ndarray,
                path: str) -> np.ndarray:
    """Columns `<prefix>_<joint>` where present, else the time derivative of `base`."""
    result = np.empty_like(base)
    gradient = None
    for i, name in enumerate(names):
        key = f"{prefix}_{name}"
        if key in table.column_names:
            result[:, i] = _numeric(table, key, path)
        else:
            if gradient is None:
                gradient = np.gradient(base, t, axis=0, edge_order=2)
            result[:, i] = gradient[:, i]
    return result


def _torque_table(t: np.ndarray, names: list[str], tau: np.ndarray) -> Any:
    """The pyarrow Table `t, tau_<joint>…`."""
    import pyarrow as pa

    return pa.table({"t": t, **{f"tau_{n}": tau[:, i] for i, n in enumerate(names)}})


def _csv_bytes(table: Any) -> list[bytes]:
    """CSV text of a table, formatted in slices on every core (pyarrow frees the GIL).

    The slices concatenate to exactly what one `write_csv` call writes.
    """
    import os
    from concurrent.futures import ThreadPoolExecutor

    import pyarrow as pa
    import pyarrow.csv as pacsv

    parts = max(1, min(os.cpu_count() or 1, 8, table.num_rows // 10_000 or 1))
    bounds = [table.num_rows * i // parts for i in range(parts + 1)]

    def write(index: int) -> bytes:
        sink = pa.BufferOutputStream()
        piece = table.slice(bounds[index], bounds[index + 1] - bounds[index])
        pacsv.write_csv(piece, sink, pacsv.WriteOptions(include_header=index == 0))
        return bytes(sink.getvalue())

    with ThreadPoolExecutor(parts) as pool:
        return list(pool.map(write, range(parts)))


def write_torques(path: str, t: np.ndarray, names: list[str], tau: np.ndarray) -> None:
    """Write `t, tau_<joint>…` to a CSV or Parquet file, atomically, full precision."""
    table = _torque_table(t, names, tau)
    if _format_of(path) == ".csv":
        def write_csv(temporary: str) -> None:
            with open(temporary, "wb") as handle:
                handle.writelines(_csv_bytes(table))
        write_with(path, write_csv)
    else:
        import pyarrow.parquet as pq

        write_with(path, lambda temporary: pq.write_table(table, temporary))


def torques_csv(t: np.ndarray, names: list[str], tau: np.ndarray) -> bytes:
    """`t, tau_<joint>…` as CSV bytes, for stdout."""
    return b"".join(_csv_bytes(_torque_table(t, names, tau)))


def summarize(robot: RobotModel, trajectory: Trajectory, tau: np.ndarray) -> Result:
    """Peak and RMS torque, peak speed and power per joint, against the URDF limits."""
    joints = robot.joints
    torque = [units.FORCE if j.prismatic else units.TORQUE for j in joints]
    speed = [units.VELOCITY if j.prismatic else units.ANGULAR_VELOCITY for j in joints]
    effort = np.array([np.nan if j.effort is None else j.effort for j in joints])
    velocity = np.array([np.nan if j.velocity is None else j.velocity for j in joints])
    peak = np.abs(tau).max(axis=0)
    peak_speed = np.abs(trajectory.qd).max(axis=0)
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = np.where(effort > 0, peak / effort, np.nan)
        speed_ratio = np.where(velocity > 0, peak_speed / velocity, np.nan)
    result = Result(
        command="inverse",
        robot=robot.description.name,
        joints=robot.names,
        columns=[
            column("peak_tau", "peak |τ|", peak, torque),
            column("rms_tau", "RMS τ", np.sqrt(np.mean(tau**2, axis=0)), torque),
            column("effort_limit", "limit", effort, torque),
            column("peak_effort_ratio", "peak/limit", ratio, [units.NUMBER] * len(joints)),
            column("peak_qd", "peak |q̇|", peak_speed, speed),
            column("velocity_limit", "q̇ limit", velocity, speed),
            column("peak_power", "peak power", np.abs(tau * trajectory.qd).max(axis=0),
                   [units.POWER] * len(joints)),
        ],
        info={"samples": len(trajectory.t),
              "duration": f"{trajectory.t[-1] - trajectory.t[0]:g} s"},
    )
    if trajectory.derived:
        result.notes.append(f"computed from q(t) by finite differences: "
                            f"{', '.join(trajectory.derived)}")
    for i, joint in enumerate(joints):
        if ratio[i] > 1:
            result.notes.append(f"joint '{joint.name}': peak torque {peak[i]:.4g} exceeds the "
                                f"effort limit {effort[i]:g} {torque[i].pretty}")
        if speed_ratio[i] > 1:
            result.notes.append(f"joint '{joint.name}': peak speed {peak_speed[i]:.4g} exceeds "
                                f"the velocity limit {velocity[i]:g} {speed[i].pretty}")
    return result
