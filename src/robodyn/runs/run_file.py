"""Writing a simulated run as a trajectory file (CSV or Parquet, by suffix).

Columns: `t`, then per joint `q_<joint>`, `qd_<joint>`, `qdd_<joint>`, `tau_<joint>`,
`qref_<joint>` (the positions the controller aims at, when it has an aim), then
`kinetic_energy`, `potential_energy`, `total_energy`; all SI (s, rad or m, N·m or N, J).
It is the format `inverse --trajectory` reads (the extra columns are known to it and
ignored), so inverse dynamics of a run gives back its τ. The file is written atomically:
nothing appears unless the whole run is written.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np

from robodyn.errors import InputError
from robodyn.runs.tables import FORMATS


def _table(columns: Mapping[str, np.ndarray]) -> Any:
    """The columns as a pyarrow Table of float64 columns, their names `visible` (a joint
    name's bidi override or control character is escaped in the header)."""
    import pyarrow as pa

    from robodyn.errors import visible

    return pa.table({visible(key): pa.array(np.asarray(value, dtype=float), type=pa.float64())
                     for key, value in columns.items()})


def check_run_path(path: str) -> None:
    """Refuse a run file whose suffix names no trajectory format (before simulating).

    Raises:
        InputError: not .csv or .parquet (and not "-").
    """
    if path != "-" and not path.lower().endswith(FORMATS):
        raise InputError(f"{path}: a run is written as CSV or Parquet",
                         f"give a file name ending in {' or '.join(FORMATS)}, or - for CSV "
                         "on stdout")


def write_run(path: str, columns: Mapping[str, np.ndarray], inputs: Iterable[str] = ()
              ) -> None:
    """Write a run's columns to `path` (.csv, .parquet, or "-" for CSV on stdout), atomically.

    Args:
        path: where; columns: name → values (N,), in order (`Run.columns()`);
        inputs: files it must not replace.

    Raises:
        InputError: a refused path (see `files`) or a failed write.
    """
    import pyarrow.csv as pacsv

    from robodyn.files import write_with

    check_run_path(path)
    table = _table(columns)
    if path == "-":
        import sys

        pacsv.write_csv(table, sys.stdout.buffer)
        sys.stdout.buffer.flush()
        return

    def write(temporary: str) -> None:
        if path.lower().endswith(".parquet"):
            import pyarrow.parquet as pq

            pq.write_table(table, temporary)
        else:
            pacsv.write_csv(table, temporary)

    write_with(path, write, inputs)
