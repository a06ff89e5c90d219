"""A simulated run written as a trajectory file: columns, formats, atomic writes."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.api import load
from robodyn.errors import InputError
from robodyn.runs.run_file import write_run
from robodyn.runs.tables import read_chunks, read_layout


@pytest.fixture(scope="module")
def run():
    """A short pd-gravity run of the two-link arm (it has an aim: qref_ columns)."""
    robot = load("two_link_arm")
    return robot, robot.simulate(q0="0 0", duration=0.05, controller="pd-gravity",
                                 target="0.2 0.1", kp=50).run


def _table(path):
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    return pq.read_table(path) if path.endswith(".parquet") else pacsv.read_csv(path)


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_a_run_reads_back_exactly_as_a_trajectory(run, suffix, tmp_path):
    """Every value round-trips bit for bit, and the trajectory reader takes the file."""
    robot, series = run
    path = str(tmp_path / f"run{suffix}")
    write_run(path, series.columns())
    table = _table(path)
    assert table.column_names == ["t", "q_shoulder", "q_elbow", "qd_shoulder", "qd_elbow",
                                  "qdd_shoulder", "qdd_elbow", "tau_shoulder", "tau_elbow",
                                  "qref_shoulder", "qref_elbow", "kinetic_energy",
                                  "potential_energy", "total_energy"]
    for name, values in series.columns().items():
        assert np.array_equal(table.column(name).to_numpy(), values), name
    chunks = list(read_chunks(read_layout(path, robot.model), robot.model))
    assert np.array_equal(np.concatenate([c.qdd for c in chunks]), series.qdd)


def test_a_run_without_an_aim_has_no_qref_columns(tmp_path):
    """τ = 0 aims nowhere: no qref_ columns."""
    series = load("pendulum").simulate(q0=1.0, duration=0.01).run
    path = str(tmp_path / "run.csv")
    write_run(path, series.columns())
    assert _table(path).column_names == ["t", "q_pivot", "qd_pivot", "qdd_pivot", "tau_pivot",
                                         "kinetic_energy", "potential_energy", "total_energy"]


def test_other_suffixes_are_refused(run, tmp_path):
    """A run is CSV or Parquet: a .json name is an input error, and nothing is written."""
    with pytest.raises(InputError, match="a run is written as CSV or Parquet"):
        write_run(str(tmp_path / "run.json"), run[1].columns())
    assert not list(tmp_path.iterdir())


def test_a_failed_write_leaves_nothing(run, tmp_path, monkeypatch):
    """An interruption while writing leaves neither the file nor a temporary one."""
    import pyarrow.csv as pacsv

    def interrupted(table, where):
        with open(where, "w") as handle:
            handle.write("t,q\n0,")
        raise KeyboardInterrupt

    monkeypatch.setattr(pacsv, "write_csv", interrupted)
    with pytest.raises(KeyboardInterrupt):
        write_run(str(tmp_path / "run.csv"), run[1].columns())
    assert not list(tmp_path.iterdir())
