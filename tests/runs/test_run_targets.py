"""runs/run_targets.py: a simulate run's q_<joint> and qref_<joint> columns found and read
back in SI, on the SCARA (revolute and prismatic joints): header units against their
definitions (π/180, 10⁻³), CSV against Parquet, chunked against whole, and the files
that hold no targets or cannot be read."""

from __future__ import annotations

import math

import numpy as np
import pyarrow as pa
import pyarrow.parquet as pq
import pytest

from robodyn.description.load import load_description
from robodyn.errors import InputError
from robodyn.model import build_model
from robodyn.runs import run_targets
from robodyn.runs.run_targets import Targets, _split, find_targets, read_targets

Q = ["q_j1", "q_j2", "q_quill", "q_j4"]  # the SCARA's joints, j1 j2 revolute, quill prismatic


@pytest.fixture(scope="module")
def scara():  # type: ignore[no-untyped-def]
    return build_model(load_description("scara"))


def _write(path, columns: dict[str, np.ndarray]) -> str:  # type: ignore[no-untyped-def]
    """A CSV or Parquet file of these columns."""
    if str(path).endswith(".parquet"):
        pq.write_table(pa.table(columns), path)
    else:
        rows = zip(*(list(map(repr, v.tolist())) for v in columns.values()), strict=True)
        path.write_text(",".join(columns) + "\n" + "\n".join(",".join(r) for r in rows) + "\n")
    return str(path)


def _run(rows: int = 6) -> dict[str, np.ndarray]:
    t = np.arange(rows) * 0.5
    columns = {"t": t} | {name: (i + 1) * t for i, name in enumerate(Q)}
    return columns | {"qref_j2 [deg]": 90.0 * t, "qref_quill [mm]": 100.0 * t}


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_targets_are_read_in_si_with_nan_where_a_joint_has_none(tmp_path, scara, suffix):
    """qref_j2 [deg] is scaled by π/180 and qref_quill [mm] by 10⁻³; j1 and j4 have no
    target and read as NaN; t and q are as written."""
    columns = _run()
    found = find_targets(_write(tmp_path / f"run{suffix}", columns), scara)
    assert found is not None
    assert (found.time, found.q) == ("t", Q)
    assert found.qref == [None, "qref_j2 [deg]", "qref_quill [mm]", None]
    assert found.scale["qref_j2 [deg]"] == pytest.approx(math.pi / 180, rel=1e-15)
    assert found.scale["qref_quill [mm]"] == pytest.approx(1e-3, rel=1e-15)
    ((t, q, qref),) = read_targets(found)
    np.testing.assert_array_equal(t, columns["t"])
    np.testing.assert_array_equal(q, np.column_stack([columns[n] for n in Q]))
    assert np.isnan(qref[:, [0, 3]]).all()
    np.testing.assert_allclose(qref[:, 1], np.radians(columns["qref_j2 [deg]"]), rtol=1e-15)
    np.testing.assert_allclose(qref[:, 2], columns["qref_quill [mm]"] / 1000, rtol=1e-15)


def test_time_and_position_units_of_the_header_apply_too(tmp_path, scara):
    """t [ms], q_j1 [deg] and q_quill [mm] reach SI by their factors, as the targets do."""
    t = np.arange(4.0)
    columns = {"t [ms]": 1000 * t, "q_j1 [deg]": 45 * t, "q_j2": t, "q_quill [mm]": 5 * t,
               "q_j4": t, "qref_j1 [deg]": 30 * t}
    found = find_targets(_write(tmp_path / "run.csv", columns), scara)
    assert found is not None and found.time == "t [ms]"
    ((t_si, q, qref),) = read_targets(found)
    np.testing.assert_allclose(t_si, t, rtol=1e-15)
    np.testing.assert_allclose(q[:, 0], np.radians(45 * t), rtol=1e-15)
    np.testing.assert_allclose(q[:, 2], 5e-3 * t, rtol=1e-15)
    np.testing.assert_allclose(qref[:, 0], np.radians(30 * t), rtol=1e-15)


def test_chunks_of_a_long_parquet_run_join_to_the_whole(tmp_path, scara, monkeypatch):
    """Read CHUNK_ROWS at a time, the chunks are consecutive and join to one reading."""
    path = _write(tmp_path / "run.parquet", _run(rows=23))
    found = find_targets(path, scara)
    assert found is not None
    (whole,) = read_targets(found)
    monkeypatch.setattr(run_targets, "CHUNK_ROWS", 5)
    chunks = list(read_targets(found))
    assert [len(c[0]) for c in chunks] == [5, 5, 5, 5, 3]
    for part, joined in zip(whole, (np.concatenate(p) for p in zip(*chunks, strict=True)),
                            strict=True):
        np.testing.assert_array_equal(part, joined)


def test_no_targets_is_none(tmp_path, scara):
    """No qref_ column, a run lacking a joint (not a simulate run), a bag or stdin: None."""
    columns = {k: v for k, v in _run().items() if not k.startswith("qref")}
    assert find_targets(_write(tmp_path / "plain.csv", columns), scara) is None
    lacking = {k: v for k, v in _run().items() if k != "q_j4"}
    assert find_targets(_write(tmp_path / "lacking.csv", lacking), scara) is None
    assert find_targets(str(tmp_path / "run.mcap"), scara) is None  # not opened
    assert find_targets("-", scara) is None


def test_a_target_in_the_wrong_unit_names_its_column(tmp_path, scara):
    """qref_j2 [mm] on a revolute joint: an InputError naming the file and the column."""
    columns = {k: v for k, v in _run().items() if not k.startswith("qref")}
    path = _write(tmp_path / "run.csv", columns | {"qref_j2 [mm]": np.ones(6)})
    with pytest.raises(InputError, match=r"run\.csv: column 'qref_j2 \[mm\]': '1 mm' is not "
                                         r"an angle"):
        find_targets(path, scara)


def test_an_unreadable_cell_is_an_input_error_naming_the_file(tmp_path, scara):
    """A target cell that is not a number: reading stops with an InputError naming the
    file and Arrow's one-line reason."""
    path = tmp_path / "run.csv"
    path.write_text("t,q_j1,q_j2,q_quill,q_j4,qref_j2\n" + "".join(
        f"{i},0,0,0,0,{'abc' if i == 3 else 1}\n" for i in range(4)))
    found = find_targets(str(path), scara)
    assert found == Targets(str(path), "t", Q, [None, "qref_j2", None, None],
                            dict.fromkeys(["t", *Q, "qref_j2"], 1.0))
    with pytest.raises(InputError) as raised:
        list(read_targets(found))
    message = str(raised.value)
    assert message.startswith(f"{path}: cannot read the run's targets: ")
    assert "'abc'" in message and "\n" not in message


@pytest.mark.parametrize("header, expected", [
    ("qref_elbow [deg]", ("qref_elbow", "deg")), ("qref_elbow", ("qref_elbow", "")),
    ("  qref_a [ rad ]  ", ("qref_a", "rad")), ("qref_a []", ("qref_a", "")),
    ("qref_a [deg] [s]", ("qref_a [deg] [s]", "")),
])
def test_a_header_splits_into_name_and_unit(header, expected):
    """'NAME [UNIT]' → (NAME, UNIT), blanks trimmed; a header not of that shape is all
    name."""
    assert _split(header) == expected
