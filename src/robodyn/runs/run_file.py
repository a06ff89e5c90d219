"""Writing a simulated run as a trajectory file (CSV or Parquet, by suffix).

Columns: `t`, then per joint `q_<joint>`, `qd_<joint>`, `qdd_<joint>`, `tau_<joint>`,
`qref_<joint>` (the positions the controller aims at, when it has an aim), then
`kinetic_energy`, `potential_energy`, `total_energy`; all SI (s, rad or m, N·m or N, J).
It is the format `inverse --trajectory` reads (the extra columns are known to it and
ignored), so inverse dynamics of a run gives back its τ. The file is written atomically:
nothing appears unless the whole run is written.
"""

from __future__ import annotations

import sys
from collections.abc import Iterable, Mapping
from typing import TYPE_CHECKING

import numpy as np

from robodyn.errors import InputError, visible
from robodyn.files import write_with
from robodyn.runs.tables import FORMATS

if TYPE_CHECKING:
    import pyarrow as pa


def _table(columns: Mapping[str, np.ndarray]) -> pa.Table:
    """The columns as a pyarrow Table of float64 columns, named exactly as given (checked
    by `check_run_names`)."""
    import pyarrow as pa

    check_run_names(columns)
    return pa.table({key: pa.array(np.asarray(value, dtype=float), type=pa.float64())
                     for key, value in columns.items()})


def check_run_names(names: Iterable[str]) -> None:
    """Refuse column names a trajectory header cannot hold as they are, so that
    `inverse --trajectory` reads them back: control characters (tab and newline too),
    bidi marks and overrides, or white space at either end.

    Raises:
        InputError: the first such name, escaped.
    """
    for name in names:
        if visible(name) != name or any(c in name for c in "\t\n\r") \
                or name != name.strip():
            shown = name.encode("unicode_escape").decode("ascii")
            raise InputError(f"column '{shown}': a "
                             "joint name with control characters or white space at an end "
                             "cannot be written faithfully in a trajectory header",
                             "rename the joint in the URDF")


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

    check_run_path(path)
    table = _table(columns)
    if path == "-":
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
