"""runs/torque_writer.py: τ(t) written chunk by chunk, read back by independent readers
(the standard library's csv, pyarrow.parquet): column names and order, measured and extra
columns, stdout, and the atomic file that an error never leaves behind.
(tests/runs/test_tables.py pins the digits of a model-only file.)"""

from __future__ import annotations

import csv
import io

import numpy as np
import pyarrow.parquet as pq
import pytest

from robodyn.errors import InputError, visible
from robodyn.runs.torque_writer import TorqueWriter


def _csv(path) -> tuple[list[str], np.ndarray]:  # type: ignore[no-untyped-def]
    """A CSV file's header and its values as floats, by the csv module."""
    rows = list(csv.reader(io.StringIO(path.read_text())))
    return rows[0], np.array(rows[1:], dtype=float)


def _columns(rng: np.random.Generator, rows: int):  # type: ignore[no-untyped-def]
    return (np.arange(rows) * 0.01, rng.normal(size=(rows, 3)), rng.normal(size=(rows, 3)),
            rng.normal(size=(rows, 2)))


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_measured_and_extra_columns_follow_the_models(tmp_path, rng, suffix):
    """Columns are t, tau_<joint> in order, tau_measured_<joint> for the measured joints in
    the order they are named (each from its joint's column of the (N, n) measured
    array), then the extra ones; every value lands in its own column."""
    t, tau, measured, extra = _columns(rng, 7)
    path = tmp_path / f"tau{suffix}"
    with TorqueWriter(str(path), ["a", "b", "c"], [], measured=["c", "a"],
                      extra=["fx_base", "fy_base"]) as writer:
        writer.write(t[:4], tau[:4], measured[:4], extra[:4])
        writer.write(t[4:], tau[4:], measured[4:], extra[4:])
    header = ["t", "tau_a", "tau_b", "tau_c", "tau_measured_c", "tau_measured_a", "fx_base",
              "fy_base"]
    expected = np.column_stack([t, tau, measured[:, 2], measured[:, 0], extra])
    if suffix == ".csv":
        names, values = _csv(path)
    else:
        table = pq.read_table(path)
        names, values = table.column_names, np.column_stack(
            [table.column(n).to_numpy() for n in table.column_names])
    assert names == header
    np.testing.assert_array_equal(values, expected)


def test_a_name_with_controls_is_escaped_in_the_header(tmp_path):
    """A joint name holding an escape and a bidi override is written as `visible` shows it
    (`\\x1b`, `\\u202e`); a newline, which `visible` keeps, is quoted by the CSV and read
    back whole."""
    name = "elbow\x1b[2J\u202eevil\nline"
    path = tmp_path / "tau.csv"
    with TorqueWriter(str(path), [name], [], measured=[name]) as writer:
        writer.write(np.zeros(1), np.ones((1, 1)), np.full((1, 1), 2.0))
    assert writer.columns == ["t", visible(f"tau_{name}"), visible(f"tau_measured_{name}")]
    assert writer.columns[1] == "tau_elbow\\x1b[2J\\u202eevil\nline"
    names, values = _csv(path)
    assert names == writer.columns
    np.testing.assert_array_equal(values, [[0.0, 1.0, 2.0]])


def test_dash_writes_csv_to_stdout_and_no_file(tmp_path, capfdbinary, rng):
    """"-" is CSV on stdout (flushed at the block's end), and no file is made."""
    t, tau, _, _ = _columns(rng, 3)
    with TorqueWriter("-", ["a", "b", "c"], []) as writer:
        writer.write(t, tau)
    text = capfdbinary.readouterr().out.decode()
    rows = list(csv.reader(io.StringIO(text)))
    assert rows[0] == ["t", "tau_a", "tau_b", "tau_c"]
    np.testing.assert_array_equal(np.array(rows[1:], dtype=float), np.column_stack([t, tau]))
    assert list(tmp_path.iterdir()) == []


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_an_error_in_the_block_leaves_the_old_file_and_no_temporary(tmp_path, suffix):
    """An exception inside the block: the file already at the path keeps its bytes and no
    temporary file is left beside it."""
    path = tmp_path / f"tau{suffix}"
    path.write_bytes(b"before")
    with pytest.raises(RuntimeError, match="stopped"), \
            TorqueWriter(str(path), ["a"], []) as writer:
        writer.write(np.zeros(2), np.ones((2, 1)))
        raise RuntimeError("stopped")
    assert path.read_bytes() == b"before"
    assert list(tmp_path.iterdir()) == [path]


def test_a_successful_block_replaces_the_file(tmp_path):
    """Without an error the new table takes the old file's place."""
    path = tmp_path / "tau.csv"
    path.write_text("old\n")
    with TorqueWriter(str(path), ["a"], []) as writer:
        writer.write(np.array([0.5]), np.array([[4.0]]))
    assert _csv(path)[0] == ["t", "tau_a"] and list(tmp_path.iterdir()) == [path]


@pytest.mark.parametrize("name, message", [
    ("tau.txt", "tau.txt: unknown trajectory format '.txt' (hint: use .csv or .parquet)"),
    ("tau", "tau: unknown trajectory format '' (hint: use .csv or .parquet)"),
])
def test_an_unknown_suffix_is_refused_before_anything_is_written(tmp_path, name, message):
    """The format comes from the suffix: another one is an InputError at construction."""
    with pytest.raises(InputError) as raised:
        TorqueWriter(str(tmp_path / name), ["a"], [])
    assert str(raised.value) == f"{tmp_path / name}{message.removeprefix(name)}"
    assert list(tmp_path.iterdir()) == []


def test_an_input_is_never_the_output(tmp_path):
    """Writing τ(t) over the run it came from is refused, naming the file; the run stays."""
    run = tmp_path / "run.csv"
    run.write_text("t,q_a\n0,0\n")
    refused = r"run\.csv: the output is the input .*run\.csv; robodyn never writes over"
    with pytest.raises(InputError, match=refused), \
            TorqueWriter(str(run), ["a"], [str(run)]) as writer:
        writer.write(np.zeros(1), np.zeros((1, 1)))
    assert run.read_text() == "t,q_a\n0,0\n"
