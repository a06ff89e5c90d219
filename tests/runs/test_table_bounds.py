"""A Parquet file may not declare more rows than its size or robodyn's bound allows."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.api import load
from robodyn.errors import InputError
from robodyn.runs import tables
from robodyn.runs.tables import read_layout


@pytest.fixture(scope="module")
def pendulum():
    return load("pendulum")


def write_parquet(path, columns, **options):
    """Write `columns` (name → array) as a Parquet file; the path as text."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    pq.write_table(pa.table(columns), path, **options)
    return str(path)


def test_small_file_declaring_millions_of_rows_is_refused(tmp_path, pendulum):
    """2 000 000 rows of a delta-encoded t and a constant q in ~100 kB: refused at once."""
    rows = 2_000_000
    joint = pendulum.model.names[0]
    path = write_parquet(tmp_path / "forged.parquet",
                         {"t": np.arange(rows, dtype=np.int64), f"q_{joint}": np.zeros(rows)},
                         use_dictionary=[f"q_{joint}"], column_encoding={
                             "t": "DELTA_BINARY_PACKED"})
    size = (tmp_path / "forged.parquet").stat().st_size
    assert tables.ROWS_PER_BYTE * size < rows  # the file is indeed small for its rows
    with pytest.raises(InputError, match=f"declares {rows} rows in {size} bytes") as caught:
        read_layout(path, pendulum.model)
    assert str(tables.FREE_ROWS) in caught.value.message


def test_real_values_at_a_byte_a_row_pass():
    """A million rows pass whatever the size, and 8 rows a byte beyond (a 1M-row panda
    file of 27 columns is ~200 MB)."""
    tables._check_parquet_rows("run.parquet", tables.FREE_ROWS, 1)
    tables._check_parquet_rows("run.parquet", 5_000_000, 5_000_000 // tables.ROWS_PER_BYTE)
    with pytest.raises(InputError, match="at most 1000000 rows"):
        tables._check_parquet_rows("run.parquet", 1_000_001, 1000)


def test_more_than_max_rows_is_refused_however_large():
    """Beyond MAX_ROWS a Parquet file is refused even when its size would allow it."""
    with pytest.raises(InputError, match=f"at most {tables.MAX_ROWS} rows"):
        tables._check_parquet_rows("run.parquet", tables.MAX_ROWS + 1, tables.MAX_BYTES)


def test_measured_values_read(tmp_path, pendulum):
    """A real trajectory (sin(t) sampled at 1 kHz) reads with every row."""
    t = np.arange(5000) * 1e-3
    joint = pendulum.model.names[0]
    path = write_parquet(tmp_path / "run.parquet", {"t": t, f"q_{joint}": 0.8 * np.sin(2 * t)})
    assert read_layout(path, pendulum.model).rows == 5000

