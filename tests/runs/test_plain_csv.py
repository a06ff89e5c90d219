"""The pyarrow-free CSV path reads and writes exactly what pyarrow reads and writes."""

from __future__ import annotations

import io
import math
import struct

import numpy as np
import pyarrow as pa
import pyarrow.csv as pacsv
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robodyn.runs import plain_csv
from robodyn.runs.plain_csv import PlainWriter, arrow_number, read_plain


def arrow_csv(columns: dict[str, list[float]]) -> bytes:
    out = io.BytesIO()
    pacsv.write_csv(pa.table({k: pa.array(v, pa.float64()) for k, v in columns.items()}), out)
    return out.getvalue()


def same(a: float, b: float) -> bool:
    """Equal as float64 bit patterns (-0.0 is not 0.0), NaN equal to NaN."""
    return struct.pack("<d", a) == struct.pack("<d", b) or (math.isnan(a) and math.isnan(b))


@settings(max_examples=300, deadline=None)
@given(st.lists(st.floats(allow_nan=True, allow_infinity=True, width=64), min_size=1,
                max_size=40))
def test_numbers_are_written_as_pyarrow_writes_them(values):
    lines = arrow_csv({"x": values}).decode().splitlines()[1:]
    assert [arrow_number(v) for v in values] == lines


def test_number_format_at_the_notation_boundaries():
    """Plain notation for decimal exponents −6…9, scientific beyond; as pyarrow."""
    values = [10.0**k * m for k in range(-12, 14) for m in (1.0, 1.5, 9.999999999999998, -3.25)]
    values += [0.0, -0.0, 5e-324, 1.7976931348623157e308, 2.0**53, 123456789.0, 1234567890.0]
    lines = arrow_csv({"x": values}).decode().splitlines()[1:]
    assert [arrow_number(v) for v in values] == lines


@settings(max_examples=200, deadline=None)
@given(st.lists(st.lists(st.floats(allow_nan=False, width=64), min_size=3, max_size=3),
                min_size=0, max_size=30),
       st.lists(st.sampled_from(["t", "tau_a", "tau b", "tau_é", "x[N*m]"]), min_size=3,
                max_size=3, unique=True))
def test_the_writer_writes_pyarrows_bytes(rows, names):
    columns = [np.array([r[i] for r in rows], dtype=float) for i in range(3)]
    out = io.BytesIO()
    writer = PlainWriter(out, names)
    writer.write(columns)
    assert out.getvalue() == arrow_csv(dict(zip(names, [c.tolist() for c in columns],
                                                strict=True)))


_cell = st.one_of(
    st.floats(allow_nan=False, allow_infinity=False, width=64).map(repr),
    st.from_regex(r"-?[0-9]{1,4}(\.[0-9]{0,4})?([eE][+-]?[0-9]{1,3})?", fullmatch=True),
    st.from_regex(r"-?\.[0-9]{1,4}", fullmatch=True),
    st.sampled_from(["+1", "nan", "inf", " 1", "1 ", "", '"1"', "1e", "0x1", "１"]),
)
_name = st.one_of(st.sampled_from(["t", "q_a", "q a", " q_b", "qd_a [deg/s]", "é"]),
                  st.sampled_from(['"t"', '"q_a"', '"a,b"', 'a"b', '""']))


@settings(max_examples=400, deadline=None)
@given(st.lists(_name, min_size=1, max_size=4),
       st.lists(st.lists(_cell, min_size=1, max_size=4), max_size=8),
       st.sampled_from(["\n", "\r\n"]), st.booleans())
def test_what_it_reads_pyarrow_reads_alike(tmp_path_factory, names, rows, newline, last):
    """Whenever the plain reader takes a file, pyarrow reads the same names and numbers."""
    text = newline.join([",".join(names), *(",".join(r) for r in rows)]) + (newline * last)
    path = tmp_path_factory.mktemp("plain") / "t.csv"
    path.write_bytes(text.encode())
    mine = read_plain(path)
    if mine is None:
        return
    reader = pacsv.open_csv(path)
    header = reader.schema.names
    types = dict.fromkeys(header, pa.float64())
    theirs = pacsv.read_csv(path, convert_options=pacsv.ConvertOptions(column_types=types))
    assert mine.names == header and mine.num_rows == theirs.num_rows
    for name in header:
        ours, arrow = mine.column(name).tolist(), theirs.column(name).to_pylist()
        assert all(same(a, b) for a, b in zip(ours, arrow, strict=True)), name


@pytest.mark.parametrize("text", [
    "t,q\n1,2\n\n3,4\n",        # a blank line: pyarrow skips it
    "\ufefft,q\n1,2\n",         # a byte-order mark
    "t,q\r1,2\r",               # old Mac line ends
    "t,q\n1,nan\n",             # a missing value
    "t,q\n1\n",                 # a missing cell
    't,q\n1,"2"\n',             # a quoted number
    "t,t\n1,2\n",               # a repeated name
    "\nt,q\n1,2\n",             # a blank first line
])
def test_anything_else_is_left_to_pyarrow(tmp_path, text):
    path = tmp_path / "t.csv"
    path.write_bytes(text.encode())
    assert read_plain(path) is None


def test_a_large_file_is_left_to_pyarrow(tmp_path, monkeypatch):
    path = tmp_path / "t.csv"
    path.write_text("t,q\n" + "0.5,1\n" * 100)
    assert read_plain(path) is not None
    monkeypatch.setattr(plain_csv, "PLAIN_BYTES", 100)
    assert read_plain(path) is None
