"""Trajectories: reading in chunks, derived derivatives, τ(t) against closed forms, summaries."""

from __future__ import annotations

import warnings
from pathlib import Path

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from robodyn.api import load
from robodyn.errors import InputError
from robodyn.runs import tables as trajectory
from robodyn.runs.tables import TorqueWriter, read_chunks, read_layout

G, MB, LB, IB = 9.81, 1.0, 0.5, 0.001


@pytest.fixture(scope="module")
def pendulum():
    return load("pendulum")


def write_csv(path, header, rows):
    body = "\n".join(",".join(repr(float(v)) for v in row) for row in rows)
    path.write_text(",".join(header) + "\n" + body + "\n")
    return str(path)


def swing(t):
    """q = 0.8 sin(2t) and its exact derivatives."""
    return 0.8 * np.sin(2 * t), 1.6 * np.cos(2 * t), -3.2 * np.sin(2 * t)


def states(path, robot):
    """Every row of a trajectory as whole arrays (t, q, qd, qdd)."""
    chunks = list(read_chunks(read_layout(path, robot.model), robot.model))
    return tuple(np.concatenate([getattr(c, key) for c in chunks])
                 for key in ("t", "q", "qd", "qdd"))


def read_torques(path):
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    table = pq.read_table(path) if str(path).endswith(".parquet") else pacsv.read_csv(path)
    return {name: table.column(name).to_numpy() for name in table.column_names}


def test_given_derivatives_give_closed_form_torques(tmp_path):
    """With q, qd, qdd given, τ(t) equals the pendulum's closed form row by row."""
    robot = load("pendulum", friction=False)
    t = np.linspace(0, 2, 201)
    q, qd, qdd = swing(t)
    path = write_csv(tmp_path / "swing.csv", ["t", "q_pivot", "qd_pivot", "qdd_pivot"],
                     np.column_stack([t, q, qd, qdd]))
    summary = robot.inverse_trajectory(path, output=str(tmp_path / "tau.csv"))
    expected = (IB + MB * LB**2) * qdd + MB * G * LB * np.sin(q)
    written = read_torques(tmp_path / "tau.csv")
    np.testing.assert_allclose(written["tau_pivot"], expected, rtol=1e-12, atol=1e-12)
    np.testing.assert_array_equal(written["t"], t)
    assert "derived" not in summary.info
    assert summary["peak_tau"][0] == pytest.approx(np.abs(expected).max())
    assert summary["rms_tau"][0] == pytest.approx(np.sqrt(np.mean(expected**2)))
    assert summary["peak_effort_ratio"][0] == pytest.approx(np.abs(expected).max() / 10.0)
    assert summary["peak_power"][0] == pytest.approx(np.abs(expected * qd).max())
    assert summary["peak_tau_time"][0] == t[np.argmax(np.abs(expected))]


def test_missing_derivatives_are_derived_and_said(tmp_path, pendulum):
    """From q(t) alone, qd and qdd come from finite differences, accurate and reported."""
    t = np.linspace(0, 2, 2001)
    q, qd, qdd = swing(t)
    path = write_csv(tmp_path / "q.csv", ["t", "q_pivot"], np.column_stack([t, q]))
    _, _, got_qd, got_qdd = states(path, pendulum)
    np.testing.assert_allclose(got_qd[:, 0], qd, atol=1e-4)
    np.testing.assert_allclose(got_qdd[1:-1, 0], qdd[1:-1], atol=2e-3)
    summary = pendulum.inverse_trajectory(path)
    assert summary.info["derived"] == ["qd_pivot", "qdd_pivot"]
    assert any("finite differences (numpy.gradient" in note and note.endswith(
        ": qd_pivot, qdd_pivot")
               for note in summary.notes)


def test_uneven_time_steps_are_differentiated_correctly(tmp_path, pendulum):
    """A quadratic q(t) on an uneven grid gives exact second-order derivatives."""
    t = np.sort(np.random.default_rng(3).uniform(0, 1, 50))
    q = 0.5 * 3.0 * t**2 + 2.0 * t
    path = write_csv(tmp_path / "uneven.csv", ["t", "q_pivot"], np.column_stack([t, q]))
    _, _, qd, qdd = states(path, pendulum)
    np.testing.assert_allclose(qd[:, 0], 3.0 * t + 2.0, rtol=1e-9)
    np.testing.assert_allclose(qdd[:, 0], 3.0, rtol=1e-7)


@settings(max_examples=40, deadline=None)
@given(rows=st.integers(3, 60), chunk=st.integers(1, 9), seed=st.integers(0, 2**16))
def test_chunked_derivatives_equal_whole_file_gradients(tmp_path_factory, rows, chunk, seed):
    """However the file is cut into chunks, every row gets the whole file's exact value
    (numpy.gradient's, to rounding)."""
    from robodyn.runs.derivatives import gradient

    robot = load("two_link_arm")
    rng = np.random.default_rng(seed)
    t = np.cumsum(rng.uniform(0.001, 0.01, rows))
    q = rng.normal(size=(rows, 2))
    folder = tmp_path_factory.mktemp("chunks")
    path = write_csv(folder / "q.csv", ["t", "q_shoulder", "q_elbow"], np.column_stack([t, q]))
    qd = gradient(q, t)
    qdd = gradient(qd, t)
    numpy_qd = np.gradient(q, t, axis=0, edge_order=2)
    np.testing.assert_allclose(qd, numpy_qd, rtol=1e-11, atol=1e-11 * np.abs(numpy_qd).max())
    import pyarrow as pa
    import pyarrow.parquet as pq

    parquet = str(folder / "q.parquet")
    pq.write_table(pa.table({"t": t, "q_shoulder": q[:, 0], "q_elbow": q[:, 1]}), parquet)
    original = trajectory.CHUNK_ROWS
    trajectory.CHUNK_ROWS = chunk
    try:
        _, got_q, got_qd, got_qdd = states(parquet, robot)
    finally:
        trajectory.CHUNK_ROWS = original
    np.testing.assert_array_equal(got_q, q)
    np.testing.assert_array_equal(got_qd, qd)
    np.testing.assert_array_equal(got_qdd, qdd)
    _, _, whole_qd, _ = states(path, robot)
    np.testing.assert_array_equal(whole_qd, qd)


@pytest.mark.parametrize("chunk", [7, 100_000])
def test_a_continuous_joints_wrapped_angle_is_unwrapped_before_derivatives(tmp_path, chunk):
    """ir6's continuous wrist_3 turning at 1.5 rad/s, logged wrapped into (−π, π] as
    encoders and ROS drivers give it: q̇ and q̈ derived are the turn's (1.5, 0), not the
    spikes of its 2π jumps; in chunks of 7 rows too (jumps across chunk boundaries); the
    revolute joints' columns are not changed."""
    robot = load("ir6")
    t = np.arange(0, 10, 0.01)
    turn = 1.5 * t - 3.0
    wrapped = np.angle(np.exp(1j * turn))
    assert np.sum(np.abs(np.diff(wrapped)) > 6) >= 2  # it wraps, more than once
    lift = 0.3 * np.sin(t)
    header = ["t", *(f"q_{name}" for name in robot.joints)]
    rows = np.column_stack([t, *([0.5 * np.ones_like(t), lift] + [0.2 * t] * 3), wrapped])
    path = write_csv(tmp_path / "turn.csv", header, rows)
    original = trajectory.CHUNK_ROWS
    trajectory.CHUNK_ROWS = chunk
    try:
        _, q, qd, qdd = states(path, robot)
    finally:
        trajectory.CHUNK_ROWS = original
    np.testing.assert_allclose(qd[:, 5], 1.5, rtol=1e-9)
    np.testing.assert_allclose(qdd[:, 5], 0.0, atol=1e-6)
    np.testing.assert_allclose(np.cos(q[:, 5]), np.cos(turn), atol=1e-12)
    np.testing.assert_array_equal(q[:, 1], lift)


def test_header_units_give_the_si_torques(tmp_path):
    """The same motion in degrees and milliseconds, with header units, gives the SI τ."""
    robot = load("pendulum")
    t = np.linspace(0, 1, 101)
    q, qd, qdd = swing(t)
    si = write_csv(tmp_path / "si.csv", ["t", "q_pivot", "qd_pivot", "qdd_pivot"],
                   np.column_stack([t, q, qd, qdd]))
    degrees = write_csv(tmp_path / "deg.csv", ["t [ms]", "q_pivot [deg]", "qd_pivot [deg/s]",
                                              "qdd_pivot [deg/s^2]"],
                        np.column_stack([t * 1e3, np.degrees(q), np.degrees(qd),
                                         np.degrees(qdd)]))
    robot.inverse_trajectory(si, output=str(tmp_path / "a.csv"))
    robot.inverse_trajectory(degrees, output=str(tmp_path / "b.csv"))
    a, b = read_torques(tmp_path / "a.csv"), read_torques(tmp_path / "b.csv")
    np.testing.assert_allclose(b["tau_pivot"], a["tau_pivot"], rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(b["t"], a["t"], rtol=1e-12)


def test_header_unit_of_the_wrong_kind_names_the_column(tmp_path, pendulum):
    """q_pivot [mm] on a revolute joint is an input error naming the column."""
    path = write_csv(tmp_path / "mm.csv", ["t", "q_pivot [mm]"], [[0, 0], [1, 1], [2, 2]])
    with pytest.raises(InputError, match=r"column 'q_pivot \[mm\]': '1 mm' is not an angle"):
        read_layout(path, pendulum.model)


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_written_torques_read_back_exactly(tmp_path, suffix):
    """τ(t) files keep every digit, CSV or Parquet, and appear whole or not at all."""
    t = np.array([0.0, 0.1, 0.2])
    tau = np.array([[1 / 3, 2e-17], [np.pi, -1e300], [0.1, 7.0]])
    path = tmp_path / f"tau{suffix}"
    with TorqueWriter(str(path), ["a", "b"], []) as writer:
        writer.write(t[:2], tau[:2])
        assert not path.exists()
        writer.write(t[2:], tau[2:])
    table = read_torques(path)
    assert list(table) == ["t", "tau_a", "tau_b"]
    np.testing.assert_array_equal(table["tau_b"], tau[:, 1])
    assert not list(tmp_path.glob(".*tmp"))


def test_a_failed_run_leaves_no_output(tmp_path, pendulum):
    """A bad row late in the file stops the run and no τ(t) file is left behind."""
    rows = [[i * 0.01, 0.1] for i in range(10)] + [[0.05, 0.1]]
    path = write_csv(tmp_path / "late.csv", ["t", "q_pivot"], rows)
    with pytest.raises(InputError, match=r"t = 0\.05 s does not increase"):
        pendulum.inverse_trajectory(path, output=str(tmp_path / "tau.parquet"))
    assert list(tmp_path.iterdir()) == [tmp_path / "late.csv"]


@pytest.mark.parametrize("header, rows, message", [
    (["q_pivot"], [[0.0]], "missing column t"),
    (["t"], [[0.0]], "missing column q_pivot"),
    (["t", "q_pivot", "qd_pivt"], [[0.0, 0.0, 0.0]],
     "unknown column 'qd_pivt'.*did you mean 'qd_pivot'"),
    (["t", "q_pivot"], [[0.0, 0.0], [0.0, 1.0], [0.1, 1.0]], "data row 2: t = 0 s does not"),
    (["t", "q_pivot"], [[0.0, 0.0], [0.1, 1.0]], "2 rows are too few to derive qd_pivot"),
    (["t", "q_pivot", "q_pivot [deg]"], [[0.0, 0.0, 0.0]], "both give q_pivot"),
    (["t", "q_pivot"], [], "a header but no data rows"),
    (["t", "q_pivot"], [[-1.7e308, 0.0], [1.7e308, 1.0], [1.79e308, 1.0]],
     r"data row 1: t = -1\.7e\+308 s is beyond ±1e\+12 s"),
    (["t", "q_pivot"], [[0.0, 0.0], [1e300, 1.0], [2e300, 0.0]],
     r"data row 2: t = 1e\+300 s is beyond ±1e\+12 s"),
    (["t", "q_pivot"], [[0.0, 0.0], [1e-300, 1.0], [2e-300, 0.0]],
     r"bad.csv: data row 2: t = 1e-300 s is less than 1e-09 s after the row before "
     r"\(t = 0 s\)"),
    (["t", "q_pivot"], [[0.0, 0.0], [5e-324, 1.0], [0.1, 0.0]],
     r"data row 2: t = 4\.9\d*e-324 s is less than 1e-09 s"),
    (["t", "q_pivot", "qd_pivot", "qdd_pivot"],
     [[0.0, 0.0, 0.0, 0.0], [0.1, 1e160, 0.0, 0.0], [0.2, 0.0, 0.0, 0.0]],
     r"data row 2 \(t = 0\.1 s\), joint 'pivot': position q_pivot = 1e\+160 is beyond"),
    (["t", "q_pivot", "tau_pivot"], [[0.0, 0.0, 1.0], [0.1, 0.1, 1e160], [0.2, 0.0, 0.0]],
     r"data row 2 \(t = 0\.1 s\), joint 'pivot': measured torque tau_pivot = 1e\+160"),
])
def test_bad_trajectories_are_named(tmp_path, pendulum, header, rows, message):
    """Each defect of a trajectory file is an input error naming what is wrong, and
    numpy warns of nothing on the way."""
    path = write_csv(tmp_path / "bad.csv", header, rows)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        with pytest.raises(InputError, match=message):
            pendulum.inverse_trajectory(path)


def test_text_in_a_number_column_names_the_column_and_value(tmp_path, pendulum):
    """A cell that is not a number is reported with its column and value."""
    path = tmp_path / "text.csv"
    path.write_text("t,q_pivot\n0,0\n0.1,abc\n0.2,0\n")
    with pytest.raises(InputError, match="column 'q_pivot': 'abc' is not a number"):
        pendulum.inverse_trajectory(str(path))


def test_empty_cell_is_reported(tmp_path, pendulum):
    """A missing value is reported with its row."""
    path = tmp_path / "hole.csv"
    path.write_text("t,q_pivot\n0,0\n0.1,\n0.2,0\n")
    with pytest.raises(InputError, match="data row 2, column 'q_pivot'"):
        pendulum.inverse_trajectory(str(path))


def test_boolean_parquet_column_is_refused(tmp_path, pendulum):
    """A Parquet column of booleans is not a number column: an input error, not a crash."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    path = str(tmp_path / "bool.parquet")
    pq.write_table(pa.table({"t": [0.0, 1.0, 2.0], "q_pivot": [True, False, True]}), path)
    with pytest.raises(InputError, match="column 'q_pivot' holds bool, not numbers"):
        pendulum.inverse_trajectory(path)


def test_unknown_format_and_missing_file(tmp_path, pendulum):
    """Only .csv and .parquet are trajectories; a missing file is named."""
    with pytest.raises(InputError, match=r"unknown trajectory format '\.xlsx'"):
        pendulum.inverse_trajectory(str(tmp_path / "a.xlsx"))
    with pytest.raises(InputError, match="no such file"):
        pendulum.inverse_trajectory(str(tmp_path / "a.csv"))


def test_effort_limit_excess_is_a_warning(tmp_path, pendulum):
    """A peak above the URDF effort limit is a warning naming joint, limit and count."""
    t = np.linspace(0, 1, 11)
    path = write_csv(tmp_path / "hard.csv", ["t", "q_pivot", "qd_pivot", "qdd_pivot"],
                     np.column_stack([t, np.zeros(11), np.zeros(11), np.full(11, 100.0)]))
    summary = pendulum.inverse_trajectory(path)
    assert summary.info["limits_exceeded"] is True
    assert any("exceeds its effort limit 10 N·m in 11 of 11 samples" in w
               for w in summary.warnings)


def test_progress_sees_every_sample_and_chunks_change_nothing(tmp_path, pendulum, monkeypatch):
    """Progress reports cover all rows; small chunks give the same torques as one batch."""
    t = np.linspace(0, 1, 1001)
    path = write_csv(tmp_path / "long.csv", ["t", "q_pivot"], np.column_stack([t, np.sin(t)]))
    pendulum.inverse_trajectory(path, output=str(tmp_path / "whole.csv"))
    monkeypatch.setattr(trajectory, "CHUNK_ROWS", 300)
    monkeypatch.setattr(trajectory, "BLOCK_BYTES", 4096)  # a small file in many batches
    seen: list[tuple[int, int]] = []
    pendulum.inverse_trajectory(path, output=str(tmp_path / "chunked.csv"),
                                on_progress=lambda done, total: seen.append((done, total)))
    assert len(seen) > 1 and seen[-1] == (1001, 1001)
    np.testing.assert_array_equal(read_torques(tmp_path / "chunked.csv")["tau_pivot"],
                                  read_torques(tmp_path / "whole.csv")["tau_pivot"])


def test_measured_torque_columns_take_units_and_name_a_wrong_one(tmp_path, pendulum):
    """tau_<joint> is a measured torque: [N*mm] converts, [deg] is an error naming it."""
    path = write_csv(tmp_path / "tau.csv", ["t", "q_pivot", "tau_pivot [N*mm]"],
                     [[0, 0, 1000], [1, 1, 2000], [2, 2, 3000]])
    layout = read_layout(path, pendulum.model)
    assert layout.measured == ("pivot",)
    (chunk,) = read_chunks(layout, pendulum.model)
    np.testing.assert_allclose(chunk.tau[:, 0], [1.0, 2.0, 3.0])
    bad = write_csv(tmp_path / "bad.csv", ["t", "q_pivot", "tau_pivot [deg]"],
                    [[0, 0, 0], [1, 1, 1], [2, 2, 2]])
    with pytest.raises(InputError, match=r"column 'tau_pivot \[deg\]': '1 deg' is not a "
                                         "torque"):
        read_layout(bad, pendulum.model)


def test_a_simulate_runs_extra_columns_are_read_and_ignored(tmp_path, pendulum):
    """qref_<joint> and the energy columns (units checked) are known: the layout lists
    them as ignored; tau_<joint> is the measured torque; the states are those of t, q_,
    qd_, qdd_."""
    header = ["t", "q_pivot", "qd_pivot", "qdd_pivot", "tau_pivot [N*m]", "qref_pivot [deg]",
              "kinetic_energy", "potential_energy [J]", "total_energy"]
    rows = [[0.0, 0.1, 0.0, 1.0, 9.0, 5.0, 1.0, 2.0, 3.0],
            [0.1, 0.2, 1.0, 1.0, 9.0, 5.0, 1.0, 2.0, 3.0]]
    path = write_csv(tmp_path / "run.csv", header, rows)
    layout = read_layout(path, pendulum.model)
    assert layout.ignored == tuple(header[5:]) and not layout.derived
    assert layout.measured == ("pivot",)
    _t, q, _qd, qdd = states(path, pendulum)
    assert q[:, 0].tolist() == [0.1, 0.2] and qdd[:, 0].tolist() == [1.0, 1.0]
    summary = pendulum.inverse_trajectory(path)
    assert any("not inputs of τ: qref_pivot [deg], kinetic_energy" in note
               for note in summary.notes)
    assert summary.info["measured"] == ["pivot"]


@pytest.mark.parametrize("column, message", [
    ("tau_pivt", "unknown column 'tau_pivt'.*did you mean 'tau_pivot'"),
    ("kinetic_enrgy", "did you mean 'kinetic_energy'"),
    ("tau_pivot [deg]", "is not a torque"),
    ("qref_pivot [N]", "is not an angle"),
    ("total_energy [m]", "is not an energy"),
])
def test_typos_in_a_runs_columns_are_refused(tmp_path, pendulum, column, message):
    """A misspelt extra column, or one with a unit of the wrong kind, is still an error."""
    path = write_csv(tmp_path / "run.csv", ["t", "q_pivot", column], [[0, 0, 0], [1, 0, 0],
                                                                      [2, 0, 0]])
    with pytest.raises(InputError, match=message):
        read_layout(path, pendulum.model)


def _swing_file(tmp_path, rows):
    t = np.linspace(0, 1, rows)
    q, qd, qdd = swing(t)
    return write_csv(tmp_path / "swing.csv", ["t", "q_pivot", "qd_pivot", "qdd_pivot"],
                     np.column_stack([t, q, qd, qdd]))


def test_a_large_file_is_counted_roughly_and_checked_as_read(tmp_path, pendulum,
                                                             monkeypatch):
    """Beyond COUNTED_BYTES the row count is an estimate (progress only): the torques are
    the same, and a file with too few rows is refused when its end is reached."""
    path = _swing_file(tmp_path, 3000)
    pendulum.inverse_trajectory(path, output=str(tmp_path / "counted.csv"))
    monkeypatch.setattr(trajectory, "COUNTED_BYTES", 0)
    monkeypatch.setattr(trajectory, "BLOCK_BYTES", 4096)
    layout = read_layout(path, pendulum.model)
    assert not layout.exact and layout.rows != 3000
    seen: list[tuple[int, int]] = []
    pendulum.inverse_trajectory(path, output=str(tmp_path / "estimated.csv"),
                                on_progress=lambda done, total: seen.append((done, total)))
    assert seen[-1][0] == 3000
    assert (tmp_path / "estimated.csv").read_bytes() == (tmp_path / "counted.csv").read_bytes()
    empty = tmp_path / "empty.csv"
    empty.write_text("t,q_pivot\n")
    with pytest.raises(InputError, match="header but no data rows"):
        pendulum.inverse_trajectory(str(empty), output=str(tmp_path / "none.csv"))
    two = write_csv(tmp_path / "two.csv", ["t", "q_pivot"], [[0, 0], [1, 1]])
    with pytest.raises(InputError, match="2 rows are too few to derive qd_pivot"):
        pendulum.inverse_trajectory(two, output=str(tmp_path / "none.csv"))
    assert not (tmp_path / "none.csv").exists()


def test_gradient_is_numpys_unequal_step_formula_in_every_window():
    """robodyn's differences are numpy.gradient's (edge_order=2) at unequal steps (to
    rounding), exactly 0 on a constant column, and a window of a run with equal steps
    gets the whole run's values bit for bit (numpy itself would switch formulas)."""
    from robodyn.runs.derivatives import gradient

    rng = np.random.default_rng(3)
    t = np.cumsum(rng.uniform(0.5, 1.5, 64))
    y = rng.normal(size=(64, 3))
    np.testing.assert_allclose(gradient(y, t), np.gradient(y, t, axis=0, edge_order=2),
                               rtol=1e-12, atol=1e-12)
    decimal = np.arange(1, 51) * 0.001  # steps equal only to rounding
    still = np.full((50, 2), 0.7312)
    assert np.abs(np.gradient(still, decimal, axis=0, edge_order=2)).max() > 0  # numpy's
    assert not gradient(still, decimal).any() and not gradient(gradient(still, decimal),
                                                               decimal).any()
    t = np.arange(400) * 1e-3
    y = np.sin(t)[:, None] * [1.0, 2.0]
    whole = gradient(y, t)
    for start in range(0, 390, 13):
        window = slice(start, start + 9)
        assert np.array_equal(gradient(y[window], t[window])[1:-1], whole[window][1:-1])


@pytest.mark.parametrize("smooth", ["off", "20 ms"])
def test_a_joint_held_still_has_no_friction_chatter(tmp_path, smooth):
    """q held exactly constant on a robot with Coulomb friction: q̇ is exactly 0 in every
    row (differences and Savitzky–Golay alike), so τ is the holding torque in every row,
    not ±c of a rounding-level q̇."""
    robot = load("quadruped")
    assert any(j.friction for j in robot.model.joints)
    names = robot.joints
    t = np.arange(1, 81) * 0.001  # decimal times: equal steps only to rounding
    q = np.tile([0.3, -0.9] * 4, (len(t), 1))
    path = write_csv(tmp_path / "still.csv", ["t", *[f"q_{n}" for n in names]],
                     np.column_stack([t, q]))
    out = tmp_path / "tau.csv"
    robot.inverse_trajectory(path, output=str(out), smooth=smooth)
    tau = np.genfromtxt(out, delimiter=",", skip_header=1)[:, 1:]
    holding = robot.gravity(q[0])["tau"]
    np.testing.assert_allclose(tau, np.tile(holding, (len(t), 1)), rtol=0, atol=1e-12)


@pytest.mark.parametrize("chunk", [7, 16_384])
def test_a_continuous_joints_wrapped_angle_counts_turns(tmp_path, chunk):
    """ir6's wrist_3 (continuous) turning at −3 rad/s, written wrapped into [−π, π):
    q̇ = −3 and q̈ = 0 through every wrap, whatever the chunks (a wrap at a chunk's
    edge too), its pose unchanged; τ equals Pinocchio's rnea of the unwrapped motion."""
    import pinocchio as pin

    robot = load("ir6", friction=False)
    names = robot.model.names
    t = np.arange(200) * 0.01
    q = np.tile([0.1, -1.0, 1.2, 0.3, -0.4, 0.0], (len(t), 1))
    q[:, 5] = 2.5 - 3.0 * t
    recorded = q.copy()
    recorded[:, 5] = (q[:, 5] + np.pi) % (2 * np.pi) - np.pi
    path = write_csv(tmp_path / "run.csv", ["t", *[f"q_{n}" for n in names]],
                     np.column_stack([t, recorded]))
    original = trajectory.CHUNK_ROWS
    trajectory.CHUNK_ROWS = chunk
    try:
        _, got, qd, qdd = states(path, robot)
        robot.inverse_trajectory(path, output=str(tmp_path / "tau.csv"), smooth="off")
    finally:
        trajectory.CHUNK_ROWS = original
    np.testing.assert_allclose(qd[:, 5], -3.0, rtol=1e-9)
    np.testing.assert_allclose(qdd[:, 5], 0.0, atol=1e-6)
    np.testing.assert_allclose(np.cos(got[:, 5]), np.cos(q[:, 5]), atol=1e-12)
    np.testing.assert_allclose(np.sin(got[:, 5]), np.sin(q[:, 5]), atol=1e-12)
    model = pin.buildModelFromUrdf(str(Path(__file__).parents[2] / "robots" / "ir6.urdf"))
    data = model.createData()
    expected = np.array([pin.rnea(model, data, np.r_[q[k, :5], np.cos(q[k, 5]), np.sin(q[k, 5])],
                                  np.r_[0, 0, 0, 0, 0, -3.0], np.zeros(6)) for k in range(len(t))])
    written = read_torques(tmp_path / "tau.csv")
    tau = np.column_stack([written[f"tau_{n}"] for n in names])
    np.testing.assert_allclose(tau, expected, atol=1e-9 * np.abs(expected).max())


@pytest.mark.parametrize("suffix", [".csv", ".parquet"])
def test_a_run_whose_file_name_is_not_utf8_is_read(tmp_path, suffix):
    """A run named with bytes that are not UTF-8 (the system gives them to Python as
    surrogates, which pyarrow cannot encode): read like any other, the same τ(t)."""
    import os

    import pyarrow as pa
    import pyarrow.parquet as pq

    robot = load("pendulum", friction=False)
    t = np.linspace(0, 2, 201)
    q, qd, qdd = swing(t)
    plain = write_csv(tmp_path / "swing.csv", ["t", "q_pivot", "qd_pivot", "qdd_pivot"],
                      np.column_stack([t, q, qd, qdd]))
    odd = os.path.join(str(tmp_path), os.fsdecode(b"r\xff") + suffix)
    if suffix == ".csv":
        Path(odd).write_bytes(Path(plain).read_bytes())
    else:
        with open(odd, "wb") as file:  # pyarrow cannot encode the name either
            pq.write_table(pa.table({"t": t, "q_pivot": q, "qd_pivot": qd,
                                     "qdd_pivot": qdd}), file)
    robot.inverse_trajectory(plain, output=str(tmp_path / "a.csv"))
    robot.inverse_trajectory(odd, output=str(tmp_path / "b.csv"))
    np.testing.assert_array_equal(read_torques(tmp_path / "a.csv")["tau_pivot"],
                                  read_torques(tmp_path / "b.csv")["tau_pivot"])
