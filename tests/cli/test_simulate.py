"""robodyn simulate through click's CliRunner: files, formats, units, exit codes, Ctrl-C."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.cli import cli

TWO_LINK_PD = ["two_link_arm", "--q0", "10 deg, 20 deg", "--controller", "pd-gravity",
               "--target", "40 deg, -30 deg", "--kp", "100 N*m/rad", "--duration", "0.5s"]


def run(*args: str, code: int = 0):
    """Run `robodyn simulate` with arguments; assert the exit code."""
    result = CliRunner().invoke(cli, ["simulate", *args], catch_exceptions=False)
    assert result.exit_code == code, (result.stdout, result.stderr)
    return result


def read(path: str) -> dict[str, np.ndarray]:
    import pyarrow.csv as pacsv
    import pyarrow.parquet as pq

    table = pq.read_table(path) if path.endswith(".parquet") else pacsv.read_csv(path)
    return {name: table.column(name).to_numpy() for name in table.column_names}


def test_a_run_goes_to_the_file_and_its_summary_to_stdout(tmp_path):
    """-o run.csv writes the run; the summary table names the controller and the file."""
    result = run(*TWO_LINK_PD, "-o", "run.csv")
    assert "robodyn simulate: two_link_arm" in result.stdout
    assert "settling 2 % [s]" in result.stdout and "run written to run.csv" in result.stdout
    assert "controller pd-gravity" in result.stdout and "kp 100 100 [N·m/rad]" in result.stdout
    columns = read("run.csv")
    assert len(columns["t"]) == 501 and columns["t"][-1] == pytest.approx(0.5)


def test_plain_si_numbers_and_units_give_the_same_run():
    """--duration 0.5 --dt 0.001 --kp 100 is --duration 500ms --dt 1 ms --kp 100 N·m/rad."""
    run(*TWO_LINK_PD, "--dt", "1 ms", "-o", "units.csv")
    plain = [a if a != "0.5s" else "0.5" for a in TWO_LINK_PD]
    plain[plain.index("100 N*m/rad")] = "100"
    run(*plain, "--dt", "0.001", "-o", "plain.csv")
    units, si = read("units.csv"), read("plain.csv")
    assert all(np.array_equal(units[key], si[key]) for key in units)


def test_inverse_of_the_run_gives_back_its_tau():
    """robodyn inverse --trajectory on the run's file returns the τ the run applied: its
    tau_<joint> columns are the measured torque, and the residual is rounding."""
    run(*TWO_LINK_PD, "-o", "run.parquet")
    result = CliRunner().invoke(cli, ["inverse", "two_link_arm", "--trajectory", "run.parquet",
                                      "-o", "tau.csv"], catch_exceptions=False)
    assert result.exit_code == 0, result.stderr
    assert "not inputs of τ: qref_shoulder" in result.stdout
    assert "measured τ against the model" in result.stdout
    recorded, computed = read("run.parquet"), read("tau.csv")
    for joint in ("shoulder", "elbow"):
        assert np.abs(recorded[f"tau_{joint}"] - computed[f"tau_{joint}"]).max() < 1e-9


def test_dash_writes_csv_to_stdout_and_the_summary_to_stderr():
    """-o - puts the run on stdout (CSV) and the summary on stderr."""
    result = run("pendulum", "--q0", "1", "--duration", "10ms", "-o", "-")
    assert result.stdout.splitlines()[0].startswith('"t","q_pivot","qd_pivot"')
    assert len(result.stdout.splitlines()) == 12
    assert "robodyn simulate: pendulum" in result.stderr


def test_the_summary_in_json_has_the_contract_shape():
    """--format json: command, robot, joints, the summary's columns with units, inputs."""
    data = json.loads(run(*TWO_LINK_PD, "--format", "json").stdout)
    assert data["command"] == "simulate" and data["joints"] == ["shoulder", "elbow"]
    assert data["units"]["final_error"] == ["rad", "rad"]
    assert data["inputs"]["simulation"]["controller"] == "pd-gravity"
    assert data["damping_ratio"] == pytest.approx([1.0, 1.0])
    assert data["final_error"][0] < data["max_error"][0]


def test_summary_file_and_run_file_together(tmp_path):
    """--summary FILE.md takes the summary; stdout stays empty."""
    result = run(*TWO_LINK_PD, "-o", "run.csv", "--summary", "summary.md")
    assert result.stdout == ""
    assert "| shoulder |" in (tmp_path / "summary.md").read_text()


def test_ctrl_c_stops_cleanly_and_writes_nothing(tmp_path, monkeypatch):
    """An interrupt in the middle of the loop exits 130 and leaves no file, not even a
    temporary one."""
    from robodyn.dynamics.simulation import loop as simulate

    calls = []

    def interrupted(*args, **kwargs):
        calls.append(1)
        if len(calls) > 100:
            raise KeyboardInterrupt
        return step(*args, **kwargs)

    step = simulate.step
    monkeypatch.setattr(simulate, "step", interrupted)
    result = CliRunner().invoke(cli, ["simulate", "pendulum", "--q0", "1", "--duration", "1",
                                      "-o", "run.csv"])
    assert result.exit_code == 130
    assert "Interrupted: nothing was written" in result.stderr
    assert not list(tmp_path.iterdir())


def test_fail_on_limits_exits_one_when_a_limit_is_exceeded():
    """τ beyond the effort limits: warnings on stderr; with --fail-on-limits, exit 1."""
    args = ["two_link_arm", "--q0", "0 0", "--controller", "pd-gravity", "--target",
            "60 deg, -40 deg", "--kp", "800", "--duration", "0.3"]
    result = run(*args)
    assert "warning: joint 'shoulder': |τ| exceeds its effort limit 50 N·m" in result.stderr
    run(*args, "--fail-on-limits", code=1)
    saturated = run(*args, "--saturate")
    assert "saturated" in saturated.stdout and "τ saturated at ±50 N·m" in saturated.stdout


def test_a_reference_file_is_tracked_by_computed_torque(tmp_path):
    """--reference FILE: the start defaults to its first row and computed torque tracks it."""
    t = np.linspace(0, 1, 101)
    rows = np.column_stack([t, 0.5 * np.sin(t), 0.2 * t, 0.5 * np.cos(t), 0.2 + 0 * t,
                            -0.5 * np.sin(t), 0 * t])
    (tmp_path / "ref.csv").write_text(
        "t,q_shoulder,q_elbow,qd_shoulder,qd_elbow,qdd_shoulder,qdd_elbow\n"
        + "\n".join(",".join(repr(float(v)) for v in row) for row in rows) + "\n")
    data = json.loads(run("two_link_arm", "--controller", "computed-torque", "--reference",
                          "ref.csv", "--kp", "100 1/s²", "--format", "json").stdout)
    assert max(data["max_error"]) < 1e-8 and data["duration"] == pytest.approx(1.0)
    assert data["inputs"]["simulation"]["reference"] == "ref.csv"


def test_a_wrench_at_a_frame_acts_during_the_run():
    """--frame/--force/--wrench-reference reach the run: the inputs record the wrench."""
    data = json.loads(run("two_link_arm", "--q0", "0 0", "--controller", "gravity",
                          "--frame", "tip", "--force", "0 0 -5 N", "--wrench-reference",
                          "world", "--duration", "0.1", "--format", "json").stdout)
    assert data["inputs"]["wrench"] == {"frame": "tip", "reference": "world",
                                        "force": [0.0, 0.0, -5.0], "moment": [0.0, 0.0, 0.0]}
    assert max(data["max_error"]) < 1e-9


@pytest.mark.parametrize("args, fragment", [
    (["pendulum", "--duration", "1"], "--q0 is required"),
    (["pendulum", "--q0", "1"], "--duration is required"),
    (["pendulum", "--q0", "1", "--duration", "1", "--kp", "5"], "--kp does not go"),
    (["pendulum", "--q0", "1", "--duration", "1", "--controller", "pd-gravity"],
     "needs --target or --reference"),
])
def test_missing_or_clashing_options_are_usage_errors(args, fragment, tmp_path):
    """A required option missing, or one that does not go with the others: exit 2, one
    Error line, no file written."""
    result = CliRunner().invoke(cli, ["simulate", *args], catch_exceptions=False)
    assert result.exit_code == 2, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: ") and fragment in lines[0]
    assert not list(tmp_path.iterdir())


@pytest.mark.parametrize("args, fragment", [
    (["pendulum", "--q0", "1", "--duration", "1 kg"], "is not a time"),
    (["pendulum", "--q0", "1", "--duration", "1", "-o", "run.json"],
     "a run is written as CSV or Parquet"),
    (["pendulum", "--q0", "1", "--duration", "1", "--controller", "pd-gravity", "--target",
      "0", "--kp", "10 1/s^2"], "is not an angular stiffness"),
])
def test_bad_options_are_one_line_errors(args, fragment, tmp_path):
    """Ill-dimensioned values: exit 3, one Error line, no file written."""
    result = CliRunner().invoke(cli, ["simulate", *args], catch_exceptions=False)
    assert result.exit_code == 3, result.stderr
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: ") and fragment in lines[0]
    assert not list(tmp_path.iterdir())


def test_the_choices_are_the_librarys():
    """The CLI's spelled-out choices equal the controllers and integrators the library has."""
    from robodyn.cli.simulate import CONTROLLER_CHOICES, INTEGRATOR_CHOICES
    from robodyn.dynamics.simulation.controllers import CONTROLLERS
    from robodyn.dynamics.simulation.integrators import INTEGRATORS

    assert CONTROLLER_CHOICES == CONTROLLERS and INTEGRATOR_CHOICES == INTEGRATORS


SRDF = """<robot name="two_link_arm">
  <group name="arm"><joint name="shoulder"/><joint name="elbow"/></group>
  <group_state name="bent" group="arm">
    <joint name="shoulder" value="0.3"/><joint name="elbow" value="-0.7"/>
  </group_state>
  <group_state name="other" group="arm">
    <joint name="shoulder" value="1.1"/><joint name="elbow" value="0.2"/>
  </group_state>
</robot>
"""


@pytest.mark.parametrize(("extra", "start"), [
    ([], [0.3, -0.7]),                                  # the first <group_state>
    (["--stance", "other"], [1.1, 0.2]),                # the one named
    (["--stance", "other", "--q0", "elbow=0.5"], [1.1, 0.5]),  # --q0 by name wins
    (["--q0", "0.1 0.2"], [0.1, 0.2]),                  # positional --q0 replaces it
])
def test_srdf_stance_gives_the_start_positions(extra, start, tmp_path, monkeypatch):
    """--srdf/--stance start the run at the stance (as gravity's q); --q0 overrides."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "arm.srdf").write_text(SRDF)
    run("two_link_arm", "--srdf", "arm.srdf", *extra, "--controller", "gravity",
        "--duration", "0.01s", "-o", "run.csv")
    columns = read("run.csv")
    assert [columns["q_shoulder"][0], columns["q_elbow"][0]] == pytest.approx(start)


def test_stance_without_srdf_is_a_usage_error():
    """--stance names a state of --srdf: alone it is a usage error (exit 2)."""
    result = run("two_link_arm", "--stance", "bent", "--duration", "0.01s", code=2)
    assert "--stance needs --srdf FILE" in result.stderr
