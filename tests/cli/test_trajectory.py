"""cli/trajectory.py: `inverse --trajectory` on the pendulum, its τ(t) and summary against
the closed form τ = (I_yy + m l²) q̈ + m g l sin q (friction off) read back with csv and
json, where each goes (files, stdout, stderr), --fail-on-limits' exit code, the notes of
held joints, and the options refused with and without a run."""

from __future__ import annotations

import csv
import io
import json

import click
import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.calc.options import (
    BaseOptions,
    ContactOptions,
    LoadOptions,
    OutputOptions,
    SourceOptions,
    StanceOptions,
    StateOptions,
    WrenchOptions,
)
from robodyn.calc.run_options import RunReadingOptions
from robodyn.cli import cli
from robodyn.cli.trajectory import Trajectory, _clashing, refuse_trajectory_options
from robodyn.runs.open import HELD_NOTES

INERTIA = 0.001 + 1.0 * 0.5 ** 2  # the pendulum's I_yy + m l² [kg·m²]
WEIGHT = 1.0 * 9.81 * 0.5  # m g l [N·m]


def _swing(path, amplitude: float, omega: float, names=("pivot",)):  # type: ignore[no-untyped-def]
    """q = A sin ωt over 2 s (201 rows) with its exact q̇ and q̈ columns, per joint."""
    t = np.linspace(0.0, 2.0, 201)
    q, qd, qdd = (amplitude * np.sin(omega * t), amplitude * omega * np.cos(omega * t),
                  -amplitude * omega ** 2 * np.sin(omega * t))
    header = ["t"] + [f"{k}_{n}" for n in names for k in ("q", "qd", "qdd")]
    rows = [[t[i]] + [v[i] for _ in names for v in (q, qd, qdd)] for i in range(len(t))]
    path.write_text(",".join(header) + "\n" + "\n".join(
        ",".join(repr(float(v)) for v in row) for row in rows) + "\n")
    return str(path), t, INERTIA * qdd + WEIGHT * np.sin(q), qd


def _table(text: str) -> tuple[list[str], np.ndarray]:
    rows = list(csv.reader(io.StringIO(text)))
    return rows[0], np.array(rows[1:], dtype=float)


def _inverse(*args: str):  # type: ignore[no-untyped-def]
    return CliRunner().invoke(cli, ["inverse", "pendulum", *args], catch_exceptions=False)


def test_torques_and_summary_are_the_closed_forms(tmp_path):
    """τ(t) in the --output file is the closed form at every row; the --summary JSON has
    its peak |τ| and RMS, the peak |q̇| = Aω, and nothing on stdout."""
    run, t, tau, qd = _swing(tmp_path / "run.csv", 0.3, 1.0)
    result = _inverse("--trajectory", run, "--no-friction", "-o", "tau.csv",
                      "--summary", "summary.json")
    assert result.exit_code == 0 and result.stdout == ""
    header, values = _table((tmp_path / "tau.csv").read_text())
    assert header == ["t", "tau_pivot"]
    np.testing.assert_allclose(values[:, 0], t, rtol=0, atol=0)
    np.testing.assert_allclose(values[:, 1], tau, rtol=1e-12, atol=1e-12)
    summary = json.loads((tmp_path / "summary.json").read_text())
    assert summary["peak_tau"][0] == pytest.approx(np.abs(tau).max(), rel=1e-12)
    assert summary["rms_tau"][0] == pytest.approx(np.sqrt(np.mean(tau ** 2)), rel=1e-12)
    assert summary["peak_qd"][0] == pytest.approx(np.abs(qd).max(), rel=1e-12)
    assert summary["samples"] == 201 and summary["limits_exceeded"] is False


def test_torques_on_stdout_put_the_summary_on_stderr(tmp_path):
    """`-o -`: stdout is the τ(t) CSV alone, the summary table goes to stderr."""
    run, _, tau, _ = _swing(tmp_path / "run.csv", 0.3, 1.0)
    result = _inverse("--trajectory", run, "--no-friction", "-o", "-")
    assert result.exit_code == 0
    header, values = _table(result.stdout)
    assert header == ["t", "tau_pivot"]
    np.testing.assert_allclose(values[:, 1], tau, rtol=1e-12, atol=1e-12)
    assert "samples: 201" in result.stderr and "torques: -" in result.stderr


def test_the_summary_goes_to_stdout_by_default(tmp_path):
    """τ(t) to a file and no --summary: the summary, in the format asked, is stdout."""
    run, _, tau, _ = _swing(tmp_path / "run.csv", 0.3, 1.0)
    result = _inverse("--trajectory", run, "--no-friction", "-o", "tau.parquet",
                      "--format", "json")
    assert result.exit_code == 0 and (tmp_path / "tau.parquet").is_file()
    assert json.loads(result.stdout)["peak_tau"][0] == pytest.approx(np.abs(tau).max())


@pytest.mark.parametrize("flag, code", [(["--fail-on-limits"], 1), ([], 0)])
def test_fail_on_limits_exits_1_when_a_limit_is_exceeded(tmp_path, flag, code):
    """A swing of q̈ up to 100 rad/s² needs 25 N·m over the 10 N·m limit: with
    --fail-on-limits the exit code is 1, without it 0; the summary says so either way."""
    run, _, tau, _ = _swing(tmp_path / "run.csv", 1.0, 10.0)
    assert np.abs(tau).max() > 10.0
    result = _inverse("--trajectory", run, "--no-friction", "-o", "tau.csv",
                      "--summary", "summary.json", *flag)
    assert result.exit_code == code
    assert json.loads((tmp_path / "summary.json").read_text())["limits_exceeded"] is True


def test_a_gentle_swing_passes_fail_on_limits(tmp_path):
    """Within every limit, --fail-on-limits exits 0."""
    run, _, _, _ = _swing(tmp_path / "run.csv", 0.3, 1.0)
    assert _inverse("--trajectory", run, "-o", "tau.csv", "--fail-on-limits").exit_code == 0


def test_held_joints_are_noted_on_stderr(tmp_path):
    """A two-link run without the elbow, and one with the shoulder locked: each held
    joint is a `note:` line on stderr, of the notes HELD_NOTES names."""
    run, _, _, _ = _swing(tmp_path / "run.csv", 0.3, 1.0, names=("shoulder",))
    result = CliRunner().invoke(cli, ["inverse", "two_link_arm", "--trajectory", run,
                                      "-o", "tau.csv", "--summary", "s.json",
                                      "--lock", "shoulder=10 deg"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    notes = [line.removeprefix("note: ") for line in result.stderr.splitlines()
             if line.startswith("note: ")]
    assert len(notes) == 2 and all(note.startswith(HELD_NOTES) for note in notes)
    assert any("elbow" in note for note in notes) and any("shoulder" in note for note in notes)
    header, values = _table((tmp_path / "tau.csv").read_text())
    assert header == ["t", "tau_shoulder", "tau_elbow"]
    # held still (q̇ = q̈ = 0) at 10° with the elbow straight: both torques are constant
    np.testing.assert_allclose(values[:, 1:], values[:1, 1:].repeat(201, axis=0), atol=1e-12)


@pytest.mark.parametrize("args, option", [
    (["--qd", "1"], "--qd"), (["--qdd", "1"], "--qdd"), (["--force", "0 0 1"], "--force"),
    (["--frame", "bob"], "--frame"), (["--terms"], "--terms"), (["--matrices"], "--matrices"),
    (["--srdf", "x.srdf"], "--srdf"),
])
def test_options_of_one_state_are_refused_with_a_run(tmp_path, args, option):
    """A run has its own q̇, q̈ and no wrench: those options are a usage error (exit 2)
    naming the option, and nothing is written."""
    run, _, _, _ = _swing(tmp_path / "run.csv", 0.3, 1.0)
    result = _inverse("--trajectory", run, "-o", "tau.csv", *args)
    assert result.exit_code == 2
    assert f"Error: {option} does not go with --trajectory" in result.stderr
    assert not (tmp_path / "tau.csv").exists()


def _given(**changes: object) -> Trajectory:
    fields = {"robot": "pendulum", "sources": SourceOptions(), "state": StateOptions(),
              "load": LoadOptions(), "wrench": WrenchOptions(), "terms": False,
              "matrices": False, "run": RunReadingOptions("run.csv"), "lock": (),
              "fail_on_limits": False, "base": BaseOptions(), "contacts": ContactOptions(),
              "stance": StanceOptions(), "output": OutputOptions()}
    return Trajectory(**(fields | changes))  # type: ignore[arg-type]


def test_clashing_options_are_named_in_order():
    """Every state option given is named, in the order of the check, as a flag; q (held
    joints' positions) is not among them."""
    assert _clashing(_given()) == []
    assert _clashing(_given(state=StateOptions(q="0", qd="1", state="s.yaml"),
                            base=BaseOptions(base_pose="0 0 1 0 0 0", base_acc="0"),
                            matrices=True)) == [
        "--qd", "--state", "--base-pose", "--base-acc", "--matrices"]


@pytest.mark.parametrize("run, lock, limits, output, option", [
    (RunReadingOptions(), (), False, OutputOptions(summary="s.json"), "--summary"),
    (RunReadingOptions(), (), True, OutputOptions(), "--fail-on-limits"),
    (RunReadingOptions(), ("a",), False, OutputOptions(), "--lock"),
    (RunReadingOptions(topic="/js"), (), False, OutputOptions(), "--topic"),
    (RunReadingOptions(time_source="header"), (), False, OutputOptions(), "--time-source"),
    (RunReadingOptions(trajectory_units="deg"), (), False, OutputOptions(),
     "--trajectory-units"),
    (RunReadingOptions(smooth="off"), (), False, OutputOptions(), "--smooth"),
])
def test_run_options_without_a_run_are_usage_errors(run, lock, limits, output, option):
    """Each option that reads or judges a run, given without --trajectory, is named."""
    with pytest.raises(click.UsageError) as raised:
        refuse_trajectory_options(run, lock, limits, output)
    assert raised.value.message == f"{option} goes with --trajectory"


def test_no_run_options_pass():
    """Nothing of a run given: no error."""
    refuse_trajectory_options(RunReadingOptions(), (), False, OutputOptions(fmt="json"))
