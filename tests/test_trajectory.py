"""Trajectories: reading, derived derivatives, τ(t) against closed forms, summaries."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.calculations import Loads, inverse_trajectory
from robodyn.errors import InputError
from robodyn.loading import load_description
from robodyn.model import build_model
from robodyn.trajectory import read_trajectory, torques_csv, write_torques

G, MB, LB, IB = 9.81, 1.0, 0.5, 0.001


@pytest.fixture(scope="module")
def pendulum():
    return build_model(load_description("pendulum"))


def write_csv(path, header, rows):
    body = "\n".join(",".join(repr(float(v)) for v in row) for row in rows)
    path.write_text(",".join(header) + "\n" + body + "\n")
    return str(path)


def swing(t):
    """q = 0.8 sin(2t) and its exact derivatives."""
    return 0.8 * np.sin(2 * t), 1.6 * np.cos(2 * t), -3.2 * np.sin(2 * t)


def test_given_derivatives_give_closed_form_torques(tmp_path, pendulum):
    """With q, qd, qdd given, τ(t) equals the pendulum's closed form row by row."""
    t = np.linspace(0, 2, 201)
    q, qd, qdd = swing(t)
    path = write_csv(tmp_path / "swing.csv", ["t", "q_pivot", "qd_pivot", "qdd_pivot"],
                     np.column_stack([t, q, qd, qdd]))
    trajectory = read_trajectory(path, pendulum)
    assert trajectory.derived == ()
    tau, summary = inverse_trajectory(pendulum, trajectory, Loads(friction=False))
    expected = (IB + MB * LB**2) * qdd + MB * G * LB * np.sin(q)
    np.testing.assert_allclose(tau[:, 0], expected, rtol=1e-12, atol=1e-12)
    peak = dict(zip([c.key for c in summary.columns], [c.values[0] for c in summary.columns],
                    strict=True))
    assert peak["peak_tau"] == pytest.approx(np.abs(expected).max())
    assert peak["rms_tau"] == pytest.approx(np.sqrt(np.mean(expected**2)))
    assert peak["peak_effort_ratio"] == pytest.approx(np.abs(expected).max() / 10.0)
    assert peak["peak_power"] == pytest.approx(np.abs(expected * qd).max())


def test_missing_derivatives_are_derived_and_said(tmp_path, pendulum):
    """From q(t) alone, qd and qdd come from finite differences, accurate and reported."""
    t = np.linspace(0, 2, 2001)
    q, qd, qdd = swing(t)
    path = write_csv(tmp_path / "q.csv", ["t", "q_pivot"], np.column_stack([t, q]))
    trajectory = read_trajectory(path, pendulum)
    assert trajectory.derived == ("qd_pivot", "qdd_pivot")
    np.testing.assert_allclose(trajectory.qd[:, 0], qd, atol=1e-4)
    np.testing.assert_allclose(trajectory.qdd[1:-1, 0], qdd[1:-1], atol=2e-3)
    _, summary = inverse_trajectory(pendulum, trajectory, Loads())
    assert any("finite differences: qd_pivot, qdd_pivot" in note for note in summary.notes)


def test_uneven_time_steps_are_differentiated_correctly(tmp_path, pendulum):
    """A quadratic q(t) on an uneven grid gives exact second-order derivatives."""
    t = np.sort(np.random.default_rng(3).uniform(0, 1, 50))
    q = 0.5 * 3.0 * t**2 + 2.0 * t
    path = write_csv(tmp_path / "uneven.csv", ["t", "q_pivot"], np.column_stack([t, q]))
    trajectory = read_trajectory(path, pendulum)
    np.testing.assert_allclose(trajectory.qd[:, 0], 3.0 * t + 2.0, rtol=1e-9)
    np.testing.assert_allclose(trajectory.qdd[:, 0], 3.0, rtol=1e-7)


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_written_torques_read_back_exactly(tmp_path, suffix):
    """τ(t) files keep every digit, CSV or Parquet."""
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    t = np.array([0.0, 0.1, 0.2])
    tau = np.array([[1 / 3, 2e-17], [np.pi, -1e300], [0.1, 7.0]])
    path = tmp_path / f"tau{suffix}"
    write_torques(str(path), t, ["a", "b"], tau)
    table = pacsv.read_csv(path) if suffix == ".csv" else pq.read_table(path)
    assert table.column_names == ["t", "tau_a", "tau_b"]
    np.testing.assert_array_equal(table.column("tau_b").to_numpy(), tau[:, 1])
    assert not list(tmp_path.glob(".*tmp"))


def test_torques_csv_for_stdout():
    """The stdout form has the same header and values."""
    text = torques_csv(np.array([0.0]), ["a"], np.array([[0.5]])).decode()
    assert text.splitlines() == ['"t","tau_a"', "0,0.5"]


@pytest.mark.parametrize("header, rows, message", [
    (["q_pivot"], [[0.0]], "missing column t"),
    (["t"], [[0.0]], "missing column q_pivot"),
    (["t", "q_pivot", "q_elbow"], [[0.0, 0.0, 0.0]], "unknown column 'q_elbow'"),
    (["t", "q_pivot"], [[0.0, 0.0], [0.0, 1.0], [0.1, 1.0]], "data row 2: t = 0 s does not"),
    (["t", "q_pivot"], [[0.0, 0.0], [0.1, 1.0]], "2 rows are too few to derive qd_pivot"),
])
def test_bad_trajectories_are_named(tmp_path, pendulum, header, rows, message):
    """Each defect of a trajectory file is an input error naming what is wrong."""
    path = write_csv(tmp_path / "bad.csv", header, rows)
    with pytest.raises(InputError, match=message):
        read_trajectory(path, pendulum)


def test_text_in_a_number_column_names_row_and_column(tmp_path, pendulum):
    """A cell that is not a number is reported with its row and column."""
    path = tmp_path / "text.csv"
    path.write_text("t,q_pivot\n0,0\n0.1,abc\n0.2,0\n")
    with pytest.raises(InputError, match="data row 2, column 'q_pivot': 'abc' is not a number"):
        read_trajectory(str(path), pendulum)


def test_empty_cell_is_reported(tmp_path, pendulum):
    """A missing value is reported with its row."""
    path = tmp_path / "hole.csv"
    path.write_text("t,q_pivot\n0,0\n0.1,\n0.2,0\n")
    with pytest.raises(InputError, match="data row 2, column 'q_pivot'"):
        read_trajectory(str(path), pendulum)


def test_unknown_format_and_missing_file(tmp_path, pendulum):
    """Only .csv and .parquet are trajectories; a missing file is named."""
    with pytest.raises(InputError, match=r"unknown trajectory format '\.xlsx'"):
        read_trajectory(str(tmp_path / "a.xlsx"), pendulum)
    with pytest.raises(InputError, match="no such file"):
        read_trajectory(str(tmp_path / "a.csv"), pendulum)


def test_effort_limit_excess_is_noted(tmp_path, pendulum):
    """A peak above the URDF effort limit is called out in the summary."""
    t = np.linspace(0, 1, 11)
    path = write_csv(tmp_path / "hard.csv", ["t", "q_pivot", "qd_pivot", "qdd_pivot"],
                     np.column_stack([t, np.zeros(11), np.zeros(11), np.full(11, 100.0)]))
    _, summary = inverse_trajectory(pendulum, read_trajectory(path, pendulum), Loads())
    assert any("exceeds the effort limit 10 N·m" in note for note in summary.notes)


def test_progress_callback_sees_every_sample(tmp_path, pendulum):
    """With a progress callback, chunks cover all samples once and match one batch."""
    t = np.linspace(0, 1, 1001)
    path = write_csv(tmp_path / "long.csv", ["t", "q_pivot"], np.column_stack([t, np.sin(t)]))
    trajectory = read_trajectory(path, pendulum)
    counts: list[int] = []
    chunked, _ = inverse_trajectory(pendulum, trajectory, Loads(), counts.append, chunk=300)
    whole, _ = inverse_trajectory(pendulum, trajectory, Loads())
    assert counts == [300, 300, 300, 101]
    np.testing.assert_array_equal(chunked, whole)
