"""Inverse dynamics over a trajectory (`run_trajectory`, `Summary`, `describe_run`): the
pendulum's τ(t) against its closed form τ = (I_yy + m l²) q̈ + m g l sin q + b q̇ +
c sign(q̇), the summary's statistics against numpy over the whole run, its limit
warnings by count, the measured-torque comparison and what a run's result says."""

from __future__ import annotations

import numpy as np
import pytest

from robodyn.description.load import load_description, parse_description
from robodyn.description.samples import samples_dir
from robodyn.dynamics.run_guard import RunSource
from robodyn.dynamics.trajectory import Summary, describe_run, run_trajectory, threads
from robodyn.errors import InputError
from robodyn.model import build_model
from robodyn.runs.derivatives import Derivation
from robodyn.runs.open import Run
from robodyn.runs.windows import Chunk

INERTIA = 0.001 + 1.0 * 0.5**2  # I_yy of the bob + m l² [kg·m²]
DAMPING, FRICTION = 0.05, 0.1  # the pivot's <dynamics>


@pytest.fixture(scope="module")
def pendulum():  # type: ignore[no-untyped-def]
    """The bundled pendulum: one joint, pivot, limits ±3.14159 rad, 10 N·m, 6 rad/s."""
    return build_model(load_description("pendulum"))


def _motion(rows: int = 301, amplitude: float = 1.2, rate: float = 2.0):  # type: ignore[no-untyped-def]
    """q = A sin(ω t) over 3 s and its exact derivatives, (N, 1) each."""
    t = np.linspace(0.0, 3.0, rows)
    q = amplitude * np.sin(rate * t)[:, None]
    qd = amplitude * rate * np.cos(rate * t)[:, None]
    qdd = -amplitude * rate**2 * np.sin(rate * t)[:, None]
    return t, q, qd, qdd


def _closed_form(pendulum, q, qd, qdd, friction: bool = True):  # type: ignore[no-untyped-def]
    """The pendulum's τ by hand, with gravity as the model has it."""
    g = float(np.linalg.norm(pendulum.model.gravity.linear))
    tau = INERTIA * qdd + 1.0 * g * 0.5 * np.sin(q)
    return tau + DAMPING * qd + FRICTION * np.sign(qd) if friction else tau


def _chunks(t, q, qd, qdd, tau=None, pieces: int = 3) -> list[Chunk]:  # type: ignore[no-untyped-def]
    return [Chunk(t[i], q[i], qd[i], qdd[i], None if tau is None else tau[i])
            for i in np.array_split(np.arange(len(t)), pieces)]


@pytest.mark.parametrize("friction", [True, False])
def test_the_torques_written_are_the_pendulums_closed_form(pendulum, friction):
    """τ(t) written chunk by chunk is the closed form (with or without the URDF's
    friction), the writer gets each chunk's times and no measured τ, and progress
    counts every row once."""
    t, q, qd, qdd = _motion()
    written, done = [], []
    run_trajectory(pendulum, _chunks(t, q, qd, qdd), friction,
                   write=lambda *row: written.append(row), progress=done.append)
    np.testing.assert_array_equal(np.concatenate([w[0] for w in written]), t)
    tau = np.concatenate([w[1] for w in written])
    np.testing.assert_allclose(tau, _closed_form(pendulum, q, qd, qdd, friction),
                               rtol=0, atol=1e-12)
    assert all(w[2] is None and w[3] is None for w in written)
    assert sum(done) == len(t) and len(done) == 3


def test_the_summary_is_numpys_over_the_whole_run(pendulum):
    """Peak |τ| and its time, RMS τ, peak |q̇| and peak |τ q̇| of the result equal numpy's
    over all rows; samples and duration are the run's; the limits are the URDF's."""
    t, q, qd, qdd = _motion()
    result = run_trajectory(pendulum, _chunks(t, q, qd, qdd), True).result()
    tau = _closed_form(pendulum, q, qd, qdd)[:, 0]
    assert result["peak_tau"][0] == pytest.approx(np.abs(tau).max(), rel=1e-12)
    assert result["peak_tau_time"][0] == t[np.abs(tau).argmax()]
    assert result["rms_tau"][0] == pytest.approx(np.sqrt((tau**2).mean()), rel=1e-12)
    assert result["peak_qd"][0] == pytest.approx(np.abs(qd).max(), rel=1e-12)
    assert result["peak_power"][0] == pytest.approx(np.abs(tau * qd[:, 0]).max(), rel=1e-12)
    assert result["effort_limit"][0] == 10.0 and result["velocity_limit"][0] == 6.0
    assert result["peak_effort_ratio"][0] == pytest.approx(np.abs(tau).max() / 10.0)
    assert result.info["samples"] == len(t) and result.info["duration"] == pytest.approx(3.0)
    assert result.info["limits_exceeded"] is False and result.warnings == []
    assert result.groups == [] and result.command == "inverse"


def test_exceeded_limits_are_warned_of_with_their_counts(pendulum):
    """Rows beyond 10 N·m, 6 rad/s and the ±3.14159 rad range: one warning each, with
    the counts of offending rows, numpy's."""
    t, q, qd, qdd = _motion(amplitude=3.3, rate=4.0)
    summary = run_trajectory(pendulum, _chunks(t, q, qd, qdd), True)
    result = summary.result()
    tau = _closed_form(pendulum, q, qd, qdd)[:, 0]
    over_effort = int((np.abs(tau) > 10).sum())
    over_speed = int((np.abs(qd) > 6).sum())
    outside = int((np.abs(q) > 3.14159).sum())
    assert over_effort and over_speed and outside
    assert result.info["limits_exceeded"] is True
    assert any(w.startswith(f"joint 'pivot': |τ| exceeds its effort limit 10 N·m in "
                            f"{over_effort} of {len(t)} samples") for w in result.warnings)
    assert any(w.startswith(f"joint 'pivot': |q̇| exceeds its velocity limit 6 rad/s in "
                            f"{over_speed} of {len(t)} samples") for w in result.warnings)
    assert (f"joint 'pivot' leaves its limits [-3.14159, 3.14159] rad in {outside} of "
            f"{len(t)} samples; computed anyway") in result.warnings


def test_a_joint_without_limits_is_never_over_them():
    """The pivot made continuous with effort and velocity limits of 0 (none): a Summary
    fed directly warns of no peak, shows no limit, and the peak's time is where |τ| is
    largest across chunks, not within the last one."""
    text = (samples_dir() / "pendulum.urdf").read_text().replace('type="revolute"',
                                                                  'type="continuous"')
    text = text.replace('<limit lower="-3.14159" upper="3.14159" effort="10" velocity="6"/>',
                        '<limit effort="0" velocity="0"/>')
    summary = Summary(build_model(parse_description(text.encode(), "free.urdf")))
    summary.add(np.array([-1.0, 0.0]), np.full((2, 1), 50.0), np.full((2, 1), 9.0),
                np.array([[1.0], [-50.0]]))
    summary.add(np.array([0.0, 1.0]), np.zeros((2, 1)), np.zeros((2, 1)),
                np.array([[1.0], [-50.0]]))
    summary.add(np.array([2.0, 3.0]), np.zeros((2, 1)), np.zeros((2, 1)),
                np.array([[20.0], [3.0]]))
    result = summary.result()
    assert result["peak_tau"][0] == 50.0 and result["peak_tau_time"][0] == 0.0
    assert np.isnan(result["effort_limit"][0]) and np.isnan(result["velocity_limit"][0])
    assert result.warnings == [] and result.info["duration"] == 4.0


def test_measured_torques_are_compared_with_the_model(pendulum):
    """τ_meas equal to the closed form with friction, the pivot measured: the comparison
    and friction-fit groups are there, the residual ≈ 0, all explained, and the fitted
    damping and friction are the URDF's."""
    t, q, qd, qdd = _motion(rows=2001)
    measured = _closed_form(pendulum, q, qd, qdd)
    written = []
    summary = run_trajectory(pendulum, _chunks(t, q, qd, qdd, measured), True,
                             write=lambda *row: written.append(row), measured=["pivot"])
    result = summary.result()
    assert [g.key for g in result.groups] == ["comparison", "friction_fit"]
    assert result["residual_rms"][0] < 1e-12
    assert result["explained"][0] == pytest.approx(1.0, abs=1e-12)
    assert result["viscous"][0] == pytest.approx(DAMPING, rel=1e-8)
    assert result["coulomb"][0] == pytest.approx(FRICTION, rel=1e-8)
    np.testing.assert_array_equal(np.concatenate([w[2] for w in written]), measured)


def test_a_bad_row_of_the_last_chunk_is_counted_over_the_run(pendulum):
    """A NaN q̈ in the third of three chunks of 10 rows: the error names its row among all
    the run's rows (26th) and the source's path."""
    t, q, qd, qdd = _motion(rows=30)
    qdd[25, 0] = np.nan
    with pytest.raises(InputError, match=r"^run\.csv: sample 26 \(t = 2\.58621 s\), joint "
                       r"'pivot': acceleration qdd_pivot = nan is not finite"):
        run_trajectory(pendulum, _chunks(t, q, qd, qdd), True,
                       source=RunSource("run.csv"))


def test_threads_are_the_cores_at_most_eight():
    """Between 1 and 8 worker threads, never more than the machine's cores."""
    import os

    assert 1 <= threads() <= min(8, os.cpu_count() or 1)


def test_describe_run_says_what_was_derived_and_compared_before_other_notes(pendulum):
    """A bag with derived q̇, q̈ by plain differences and a measured pivot: the source,
    derived columns and derivation in info, the derivation's note with the advice to
    smooth, the reading notes and the τ_meas sentences, all before the existing notes."""
    result = Summary(pendulum).result()
    result.notes.append("already there")
    run = Run("run.bag", "bag", 10, ("qd_pivot", "qdd_pivot"), Derivation(), ("pivot",),
              ["merged two topics"], iter(()))
    describe_run(result, run, friction=False)
    assert result.info["source"] == "bag"
    assert result.info["derived"] == ["qd_pivot", "qdd_pivot"]
    assert result.info["derivatives"] == {"method": "numpy.gradient", "order": 2}
    assert result.info["measured"] == ["pivot"]
    assert result.notes[0].startswith("derived from q(t) by second-order finite differences")
    assert result.notes[0].endswith(": qd_pivot, qdd_pivot")
    assert "--smooth WINDOW fits them instead" in result.notes[1]
    assert result.notes[2] == "merged two topics"
    assert "the JointState efforts" in result.notes[3]
    assert "rigid-body τ (no friction)" in result.notes[3]
    assert result.notes[-1] == "already there"
    assert not any(note.startswith("no measured torque") for note in result.notes)


def test_describe_run_of_a_table_names_its_columns_and_the_unmeasured(tmp_path):
    """A table with all columns given, one joint of two measured and ignored simulate
    columns: no source or derivation, the unmeasured joint named, the tau_<joint>
    columns and the friction in the model's sentence."""
    arm = build_model(load_description("two_link_arm"))
    result = Summary(arm).result()
    ignored = tuple(f"qref_{i}" for i in range(9))
    run = Run("run.csv", "table", 10, (), Derivation(), ("elbow",), [], iter(()), ignored)
    describe_run(result, run, friction=True)
    assert "source" not in result.info and "derived" not in result.info
    assert result.notes[0] == ("columns of a simulate run, read but not inputs of τ: "
                               + ", ".join(ignored[:8]) + " …")
    assert result.notes[1] == "no measured torque for shoulder: not compared"
    assert "the tau_<joint> columns" in result.notes[2]
    assert "rigid-body τ + URDF friction" in result.notes[2]
