"""τ(t) written chunk by chunk to CSV or Parquet (or CSV on stdout), atomically, by
pyarrow."""

from __future__ import annotations

import sys
from types import TracebackType
from typing import Any

import numpy as np

from robodyn.errors import visible
from robodyn.files import atomic_path
from robodyn.runs.formats import format_of


class TorqueWriter:
    """Writes `t, tau_<joint>…` (and `tau_measured_<joint>…` when a run has measured
    torques) chunk by chunk to a CSV or Parquet file, or as CSV to stdout ("-").

    The file appears only when the block ends without an error (atomically); an error
    leaves nothing.

    Args:
        path: a .csv or .parquet file, or "-".
        names: the joints, in column order.
        inputs: files the output must not replace.
        measured: the joints with measured torques (their columns follow the model's).
        extra: names of further columns (a floating base's wrench or contact forces),
            written last.
    """

    def __init__(self, path: str, names: list[str], inputs: list[str],
                 measured: list[str] | tuple[str, ...] = (),
                 extra: list[str] | tuple[str, ...] = ()) -> None:
        self.path = path
        self.measured = [names.index(name) for name in measured]
        self.columns = [visible(c) for c in (  # a joint name's controls escaped
            ["t"] + [f"tau_{n}" for n in names]
            + [f"tau_measured_{names[i]}" for i in self.measured] + list(extra))]
        self._stdout = path == "-"
        if not self._stdout:
            format_of(path)
        self._target = None if self._stdout else atomic_path(path, inputs)
        self._writer: Any = None

    def __enter__(self) -> TorqueWriter:
        import pyarrow as pa
        import pyarrow.csv as pacsv

        self._schema = pa.schema([(name, pa.float64()) for name in self.columns])
        if self._stdout:
            self._writer = pacsv.CSVWriter(sys.stdout.buffer, self._schema)
            return self
        assert self._target is not None
        temporary = self._target.__enter__()
        if self.path.lower().endswith(".parquet"):
            import pyarrow.parquet as pq

            self._writer = pq.ParquetWriter(temporary, self._schema)
        else:
            self._writer = pacsv.CSVWriter(temporary, self._schema)
        return self

    def write(self, t: np.ndarray, tau: np.ndarray, measured: np.ndarray | None = None,
              extra: np.ndarray | None = None) -> None:
        """Append rows: times [s], model torques (N, n) [N·m] or [N], the measured
        torques (N, n) when the writer has measured columns, and the extra columns
        (N, k) when it has any."""
        columns = [t] + [tau[:, i] for i in range(tau.shape[1])]
        if self.measured:
            assert measured is not None
            columns += [measured[:, i] for i in self.measured]
        if extra is not None:
            columns += [extra[:, i] for i in range(extra.shape[1])]
        import pyarrow as pa

        # the columns' own buffers as float64 arrays: pa.array(ndarray) would do the same
        # but looks for numpy.ma's masked arrays first, importing numpy.ma (11 ms)
        buffers = [np.ascontiguousarray(column, dtype=np.float64) for column in columns]
        arrays = [pa.Array.from_buffers(pa.float64(), len(b), [None, pa.py_buffer(b)])
                  for b in buffers]
        self._writer.write(pa.RecordBatch.from_arrays(arrays, schema=self._schema))

    def __exit__(self, kind: type[BaseException] | None, error: BaseException | None,
                 trace: TracebackType | None) -> None:
        self._writer.close()
        if self._stdout:
            sys.stdout.buffer.flush()
            return
        assert self._target is not None
        self._target.__exit__(kind, error, trace)
