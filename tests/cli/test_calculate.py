"""The command line through click's CliRunner: outputs, exit codes, messages."""

from __future__ import annotations

import json
import re
import subprocess
import sys

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.cli import cli

from support import corpus_dir, sample

POSE = "0, -90 deg, 90 deg, 0, 0, 0"
G, MB, LB, IB = 9.81, 1.0, 0.5, 0.001


def run(*args: str, code: int = 0):
    """Run robodyn with arguments; assert the exit code."""
    result = CliRunner().invoke(cli, list(args), catch_exceptions=False)
    assert result.exit_code == code, (result.stdout, result.stderr)
    return result


def run_json(*args: str) -> dict:
    return json.loads(run(*args, "--format", "json").stdout)


def assert_one_line_error(result, *fragments: str) -> None:
    """Exit 3, exactly one 'Error: …' line on stderr, no traceback, nothing on stdout."""
    assert result.exit_code == 3, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: "), result.stderr
    assert "Traceback" not in result.stderr and result.stdout == ""
    for fragment in fragments:
        assert fragment in lines[0], lines[0]


def error(*args: str):
    return CliRunner().invoke(cli, list(args), catch_exceptions=False)


# ------------------------------------------------------------------ results

def test_inverse_json_has_the_contract_shape():
    """inverse JSON: command, robot, joints, tau, units; tau matches the pendulum's closed form."""
    q, v, a = 0.7, 1.3, -2.0
    data = run_json("inverse", "pendulum", "--q", str(q), "--qd", str(v), "--qdd", str(a))
    assert data["command"] == "inverse" and data["robot"] == "pendulum"
    assert data["joints"] == ["pivot"] and data["units"]["tau"] == ["N*m"]
    expected = (IB + MB * LB**2) * a + MB * G * LB * np.sin(q) + 0.05 * v + 0.1
    assert data["tau"][0] == pytest.approx(expected, rel=1e-12)


def test_inverse_terms_add_up_and_matrices_are_printed():
    """--terms gives each term, summing to τ; --matrices adds a symmetric M and C."""
    data = run_json("inverse", "ir6", "--q", POSE, "--qd", "0.1 0.2 0.3 0.4 0.5 0.6",
                    "--qdd", "1 1 1 1 1 1", "--terms", "--matrices", "--force", "0 0 -10")
    total = sum(np.array(data[k]) for k in ("inertial", "coriolis", "gravity", "external",
                                            "friction"))
    np.testing.assert_allclose(data["tau"], total, rtol=1e-12, atol=1e-12)
    M = np.array(data["mass_matrix"])
    np.testing.assert_array_equal(M, M.T)
    assert np.array(data["coriolis_matrix"]).shape == (6, 6)
    assert data["wrench"]["frame"] == "tool0"
    assert data["wrench"]["reference"] == "local-world-aligned"


def test_no_friction_removes_the_friction_term():
    """--no-friction: τ has no damping or Coulomb part."""
    data = run_json("inverse", "pendulum", "--q", "0", "--qd", "2", "--no-friction")
    assert data["tau"] == [0.0] and data["inputs"]["friction"] is False


def test_named_joint_values_and_units_on_the_command_line():
    """--q "shoulder=90 deg" sets one joint; g matches the two-link closed form."""
    data = run_json("gravity", "two_link_arm", "--q", "elbow=90 deg")
    # link 1 horizontal, link 2 straight up: only link 1's mass and joint 2's mass at l1
    np.testing.assert_allclose(data["tau"], [(1.0 + 0.5) * G * 1.0, 0.0], atol=1e-12)


def test_textbook_forward_reproduces_the_lesson():
    """forward with M, c, g, τ by hand gives q̈ = [27.8/7, 11.3/7]."""
    args = ["forward", "--mass-matrix", "4 1; 1 2", "--bias", "0.5 -0.2",
            "--gravity-torque", "12 3", "--tau", "30 10"]
    data = run_json(*args)
    np.testing.assert_allclose(data["qdd"], [27.8 / 7, 11.3 / 7], rtol=1e-14)
    table = run(*args).stdout
    assert "3.97143" in table and "1.61429" in table


def test_forward_on_a_robot_inverts_inverse():
    """forward(inverse(q̈)) = q̈ through the CLI, friction included."""
    qdd = "0.5, -1, 2, 0.1, 0.2, -0.3"
    tau = run_json("inverse", "ir6", "--q", POSE, "--qd", "1 1 1 1 1 1", "--qdd", qdd)["tau"]
    result = run_json("forward", "ir6", "--q", POSE, "--qd", "1 1 1 1 1 1",
                      "--tau", " ".join(repr(t) for t in tau))
    np.testing.assert_allclose(result["qdd"], [0.5, -1, 2, 0.1, 0.2, -0.3], atol=1e-9)


def test_gravity_with_payload_shows_both_and_the_difference():
    """--payload: τ with and without, and their difference = m g l sin q at the bob."""
    q = 0.4
    data = run_json("gravity", "pendulum", "--q", str(q), "--payload", "500 g",
                    "--payload-frame", "bob", "--payload-com", "0 0 -500 mm")
    assert data["payload_delta"][0] == pytest.approx(0.5 * G * LB * np.sin(q), rel=1e-12)
    assert data["tau"][0] == pytest.approx(data["tau_without_payload"][0]
                                           + data["payload_delta"][0])
    assert data["inputs"]["payload"] == {"mass": 0.5, "frame": "bob", "com": [0.0, 0.0, -0.5],
                                         "inertia": [[0.0] * 3] * 3}


def test_wrench_names_its_reference_and_convention():
    """wrench: τ = Jᵀ F, and every format says which reference was used."""
    data = run_json("wrench", "ir6", "--q", POSE, "--frame", "tool0", "--force", "0 0 -50")
    assert data["tau"][1] == pytest.approx(-50 * 0.425, rel=1e-12)  # upper arm horizontal
    assert "exerted by the robot" in data["wrench"]["convention"]
    for fmt in ("table", "md"):
        out = run("wrench", "ir6", "--q", POSE, "--frame", "tool0", "--force", "0 0 -50",
                  "--reference", "local", "--format", fmt).stdout
        assert "wrench at tool0 (local, exerted by the robot)" in out


def test_wrench_with_payload_adds_the_payload_weight():
    """wrench --payload: τ = Jᵀ F + the payload's holding torque (not the robot's weight)."""
    args = ["--q", POSE, "--frame", "tool0", "--force", "0 0 -50"]
    data = run_json("wrench", "ir6", *args, "--payload", "2 kg")
    # the tool is 0.425 m out from shoulder_lift with the upper arm horizontal
    assert data["payload_torque"][1] == pytest.approx(2 * G * 0.425, rel=1e-12)
    assert data["wrench_torque"][1] == pytest.approx(-50 * 0.425, rel=1e-12)
    assert data["tau"][1] == pytest.approx((2 * G - 50) * 0.425, rel=1e-12)


def test_wrench_takes_a_floating_base_and_contacts():
    """wrench --base floating: the quadruped's front-left foot pressing 10 N down leaves
    the base to be held down by 10 N (world axes, the moment (p_foot − p_base) ×
    (0, 0, −10), the trunk at the origin); with the other three feet as contacts their
    forces take it (10 N down in all) and the base needs nothing. Before, --base was
    no option of wrench (the API raised an AssertionError)."""
    stance = ["--q", "0.5 -1 0.5 -1 0.5 -1 0.5 -1", "--frame", "FL_foot", "--force",
              "0 0 -10", "--base", "floating"]
    free = run_json("wrench", "quadruped", *stance)
    assert free["base"]["wrench"][:3] == pytest.approx([0, 0, -10], abs=1e-12)
    assert free["inputs"]["base"]["type"] == "floating"
    held = run_json("wrench", "quadruped", *stance, "--contact", "FR_foot", "--contact",
                    "HL_foot", "--contact", "HR_foot")
    assert held["base"]["wrench"] == pytest.approx([0.0] * 6, abs=1e-12)
    assert np.sum([c["force"] for c in held["contacts"]], axis=0) == pytest.approx(
        [0, 0, -10], abs=1e-9)


@pytest.mark.parametrize("command", [
    ["gravity"], ["inverse"], ["wrench", "--frame", "FL_FOOT", "--force", "0 0 -1"],
    ["forward", "--tau", "0 0 0 0 0 0 0 0 0 0 0 0"],
    ["simulate", "--duration", "0.002", "--format", "json"]])
def test_a_stance_joint_the_robot_lacks_is_one_warning_in_every_format(tmp_path, command):
    """An SRDF stance naming a joint solo12 does not have: the warning is on stderr once
    and in the JSON's warnings (it reached stderr only, so JSON readers never saw it)."""
    srdf = tmp_path / "solo.srdf"
    srdf.write_text((corpus_dir() / "solo_description/srdf/solo.srdf").read_text().replace(
        '<joint name="FL_HAA" value="0.1" />',
        '<joint name="FL_HAA" value="0.1" /><joint name="tail" value="0.2" />', 1))
    path = str(corpus_dir() / "solo_description/robots/solo12.urdf")
    args = [command[0], path, *command[1:], "--base", "floating", "--srdf", str(srdf)]
    if command[0] != "simulate":
        args += ["--format", "json"]
    result = run(*args)
    message = "stance 'standing': 1 joint is not the robot's own and is ignored (tail)"
    assert result.stderr.count(message) == 1
    assert message in json.loads(result.stdout)["warnings"]


def test_prismatic_units_in_every_format():
    """scara: the quill's torque is in N, the others in N·m, in table, csv, md and json;
    tables keep one style: both units in the heading (revolute's first), bare cells, a
    line naming the prismatic joints, the state as '… [rad | m]'."""
    args = ["gravity", "scara", "--q", "0 0 0.1 0"]
    assert run_json(*args)["units"]["tau"] == ["N*m", "N*m", "N", "N*m"]
    table = run(*args).stdout
    assert "┃ joint ┃ τ [N·m | N] ┃" in table and "│ quill │      -7.848 │" in table
    assert "units [revolute | prismatic]: prismatic joints quill\n" in table
    assert "state: q = 0 0 0.1 0 [rad | m]\n" in table and " N·m │" not in table
    csv_text = [line for line in run(*args, "--format", "csv").stdout.splitlines()
                if not line.startswith("#")]
    assert csv_text[0] == ("joint,tau,effort_limit,effort_ratio,input_q,tau_unit,"
                           "effort_limit_unit,effort_ratio_unit,input_q_unit")
    assert csv_text[3].startswith("quill,-7.848") and csv_text[3].endswith(",N,N,,m")
    markdown = run(*args, "--format", "md").stdout
    assert "| joint | τ [N·m \\| N] |" in markdown and "| quill | -7.848 |" in markdown
    assert run_json(*args)["units"]["effort_limit"] == ["N*m", "N*m", "N", "N*m"]


def test_output_file_is_written_and_stdout_is_empty(tmp_path):
    """--output writes the rendered result to the file only."""
    target = tmp_path / "g.json"
    result = run("gravity", "ir6", "--q", POSE, "--format", "json", "--output", str(target))
    assert result.stdout == "" and json.loads(target.read_text())["command"] == "gravity"


def test_failed_command_leaves_no_output_file(tmp_path):
    """A bad input never leaves a partial or empty output file behind."""
    target = tmp_path / "g.json"
    assert_one_line_error(error("gravity", "ir6", "--q", "1 2", "--output", str(target)))
    assert list(tmp_path.iterdir()) == []


def test_state_outside_limits_warns_and_computes():
    """A pose past the limits is computed (exit 0) with a warning on stderr."""
    result = run("gravity", "scara", "--q", "0 0 0.3 0", "--format", "json")
    assert "warning: joint 'quill' at 0.3 m is outside its limits" in result.stderr
    assert json.loads(result.stdout)["tau"][2] == pytest.approx(-0.8 * G)


def test_rotor_file_adds_armature(tmp_path):
    """--rotors: J_rotor G² adds to the pendulum's inertia."""
    rotors = tmp_path / "rotors.toml"
    rotors.write_text("[pivot]\nrotor_inertia = 1e-4\ngear_ratio = 10\n")
    data = run_json("inverse", "pendulum", "--q", "0", "--qdd", "2", "--rotors", str(rotors))
    assert data["tau"][0] == pytest.approx((IB + MB * LB**2 + 0.01) * 2, rel=1e-12)


def test_custom_gravity_is_used_and_reported():
    """--gravity sets the vector; outputs state it."""
    data = run_json("gravity", "pendulum", "--q", "90 deg", "--gravity", "0 0 -1.62")
    assert data["tau"][0] == pytest.approx(MB * 1.62 * LB)
    assert data["inputs"]["gravity"] == [0.0, 0.0, -1.62]


# ------------------------------------------------------------------ trajectories

def _trajectory(tmp_path, rows=50):
    t = np.linspace(0, 1, rows)
    path = tmp_path / "traj.csv"
    lines = ["t,q_pivot"] + [f"{float(ti)!r},{float(0.5 * np.sin(3 * ti))!r}" for ti in t]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.mark.parametrize("fmt", ["json", "table", "md", "csv"])
def test_trajectory_to_file_with_summary_on_stdout(tmp_path, fmt):
    """--trajectory --output: τ(t) in the file, the summary on stdout in any format."""
    out = tmp_path / "tau.csv"
    result = run("inverse", "pendulum", "--trajectory", str(_trajectory(tmp_path)),
                 "--output", str(out), "--format", fmt)
    if fmt == "json":
        summary = json.loads(result.stdout)
        assert summary["samples"] == 50 and "peak_tau" in summary and "rms_tau" in summary
        assert summary["derived"] == ["qd_pivot", "qdd_pivot"]
        assert summary["torques"] == str(out)
    else:
        assert ("rms_tau" if fmt == "csv" else "RMS τ") in result.stdout
        assert "warning" not in result.stderr
    rows = out.read_text().splitlines()
    assert rows[0] == '"t","tau_pivot"' and len(rows) == 51


def test_trajectory_summary_to_a_file_in_the_format_of_its_suffix(tmp_path):
    """--summary s.json writes the JSON summary there; stdout stays empty."""
    summary = tmp_path / "s.json"
    result = run("inverse", "pendulum", "--trajectory", str(_trajectory(tmp_path)),
                 "--output", str(tmp_path / "tau.parquet"), "--summary", str(summary))
    assert result.stdout == "" and json.loads(summary.read_text())["samples"] == 50
    assert (tmp_path / "tau.parquet").is_file()


def test_trajectory_torques_to_stdout_with_dash(tmp_path):
    """-o - : τ(t) CSV goes to stdout, the summary to stderr."""
    result = run("inverse", "pendulum", "--trajectory", str(_trajectory(tmp_path)), "-o", "-")
    assert result.stdout.splitlines()[0] == '"t","tau_pivot"'
    assert "peak |τ|" in result.stderr


def test_trajectory_limits_are_warnings_and_fail_on_limits_exits_1(tmp_path):
    """A trajectory past the effort limit warns with 'warning:'; --fail-on-limits exits 1."""
    t = np.linspace(0, 1, 11)
    path = tmp_path / "hard.csv"
    path.write_text("t,q_pivot,qd_pivot,qdd_pivot\n" + "".join(
        f"{float(ti)!r},0,0,100\n" for ti in t))
    result = run("inverse", "pendulum", "--trajectory", str(path), "--format", "json")
    assert "warning: joint 'pivot': |τ| exceeds its effort limit 10 N·m" in result.stderr
    assert json.loads(result.stdout)["limits_exceeded"] is True
    run("inverse", "pendulum", "--trajectory", str(path), "--fail-on-limits", code=1)


def test_trajectory_refuses_single_state_options(tmp_path):
    """--trajectory with --qd is a usage error (exit 2); --q gives held joints' values."""
    result = error("inverse", "pendulum", "--trajectory", str(_trajectory(tmp_path)),
                   "--qd", "0")
    assert result.exit_code == 2 and "--qd does not go with --trajectory" in result.stderr


# ------------------------------------------------------------------ errors

@pytest.mark.parametrize("args, fragments", [
    (["gravity", "no_such_robot", "--q", "0"], ["no_such_robot", "the names are ir6"]),
    (["gravity", "ir6", "--q", "1 2"], ["expected 6 values, one per joint (shoulder_pan"]),
    (["gravity", "ir6", "--q", "0, 3 kg, 0, 0, 0, 0"],
     ["--q of joint 'shoulder_lift': '3 kg' is not an angle"]),
    (["gravity", "ir6", "--q", "wrist_9=1"], ["no joint named 'wrist_9'", "wrist_3"]),
    (["wrench", "ir6", "--q", POSE, "--frame", "hand", "--force", "1 0 0"],
     ["no frame named 'hand'", "tool0"]),
    (["gravity", "ir6", "--q", POSE, "--payload", "2 kg", "--payload-frame", "base_link"],
     ["fixed to the world"]),
    (["gravity", "ir6", "--q", POSE, "--payload", "2 m"], ["'2 m' is not a mass"]),
    (["gravity", "ir6", "--q", POSE, "--gravity", "0 -9.81"], ["expected 3 values"]),
    (["forward", "--mass-matrix", "1 2; 2 1", "--bias", "0 0", "--gravity-torque", "0 0",
      "--tau", "1 1"], ["not positive definite"]),
    (["forward", "--mass-matrix", "1 0; 0 1", "--bias", "0 0 0", "--gravity-torque", "0 0",
      "--tau", "1 1"], ["--bias: expected 2 values"]),
    (["inverse", "ir6", "--q", POSE, "--rotors", "/nonexistent/rotors.toml"],
     ["cannot open the rotor file: no such file"]),
    (["inverse", "pendulum", "--trajectory", "/nonexistent/t.csv"], ["no such file"]),
])
def test_bad_inputs_give_one_clear_line_and_exit_3(args, fragments):
    """Every bad input: exit 3, one 'Error:' line naming what is wrong, no traceback."""
    assert_one_line_error(error(*args), *fragments)


@pytest.mark.parametrize("text, fragments", [
    ("<robot name='r'><link name='a'>", ["bad.urdf:1: malformed XML"]),
    ('<?xml version="1.0"?>\n<!DOCTYPE r [<!ENTITY e SYSTEM "file:///etc/passwd">]>\n'
     "<robot name='r'><link name='&e;'/></robot>", ["DTDs, entities and XInclude are refused"]),
    ("<robot name='r'><link name='a'><inertial><mass value='heavy'/><inertia ixx='1' ixy='0' "
     "ixz='0' iyy='1' iyz='0' izz='1'/></inertial></link></robot>",
     ["link 'a'", "'heavy' is not a number"]),
    ("<robot name='r'><link name='a'><inertial><inertia ixx='1' ixy='0' ixz='0' iyy='1' "
     "iyz='0' izz='1'/></inertial></link></robot>", ["link 'a': <inertial> has no <mass>"]),
    ("<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='fixed'>"
     "<parent link='a'/><child link='b'/></joint></robot>", ["has no moving joint"]),
    ("<robot name='r'><link name='a'/><link name='b'/><joint name='j' type='floating'>"
     "<parent link='a'/><child link='b'/></joint></robot>", ["joint 'j' is floating"]),
])
def test_bad_urdfs_give_one_clear_line_and_exit_3(tmp_path, text, fragments):
    """Malformed, hostile or unusable URDFs: exit 3 with file, element and value."""
    urdf = tmp_path / "bad.urdf"
    urdf.write_text(text)
    result = error("gravity", str(urdf), "--q", "0")
    assert_one_line_error(result, str(urdf), *fragments)
    assert "root:" not in result.stderr  # /etc/passwd never leaks


FREE_CUBE = ("<robot name='cube'><link name='body'><inertial><origin xyz='0 0 0.1'/>"
             "<mass value='2'/><inertia ixx='0.1' ixy='0' ixz='0' iyy='0.1' iyz='0' izz='0.1'/>"
             "</inertial></link></robot>")


def test_a_free_body_without_joints_is_computed_on_a_floating_base(tmp_path):
    """A rigid body with no joint (most of pybullet_data's objects) floats: gravity,
    inverse and forward take no joint values (--q "" or none at all) and give the
    closed-form base wrench m·g and base acceleration g."""
    urdf = tmp_path / "cube.urdf"
    urdf.write_text(FREE_CUBE)
    floating = ("--base", "floating", "--base-pose", "1 2 3 0 0 0")
    for q in (("--q", ""), ()):
        held = run_json("gravity", str(urdf), *q, *floating)
        assert held["joints"] == [] and held["tau"] == []
        force, moment = np.array(held["base"]["wrench"][:3]), held["base"]["wrench"][3:]
        np.testing.assert_allclose(force, [0, 0, 2 * G], rtol=1e-12)
        np.testing.assert_allclose(moment, [0, 0, 0], atol=1e-12)  # COM above the origin
        pushed = run_json("inverse", str(urdf), *q, *floating, "--base-acc", "1 0 0 0 0 0")
        np.testing.assert_allclose(pushed["base"]["wrench"][:3], [2, 0, 2 * G], rtol=1e-12)
        falling = run_json("forward", str(urdf), *q, *(("--tau", "") if q else ()), *floating)
        np.testing.assert_allclose(falling["base"]["acceleration"], [0, 0, -G, 0, 0, 0],
                                   atol=1e-12)


def test_a_free_body_takes_a_wrench_without_joint_values(tmp_path):
    """wrench on a free body needs no --q (it was "--q is required" before loading):
    the base takes the whole wrench, the robot exerting F at its origin."""
    urdf = tmp_path / "cube.urdf"
    urdf.write_text(FREE_CUBE)
    data = run_json("wrench", str(urdf), "--base", "floating", "--frame", "body",
                    "--force", "1 2 3")
    assert data["tau"] == []
    np.testing.assert_allclose(data["base"]["wrench"], [1, 2, 3, 0, 0, 0], atol=1e-12)


@pytest.mark.parametrize("args, fragment", [
    (["gravity", "ir6"], "--q is required"),
    (["forward", "--tau", "1"], "give ROBOT, or --mass-matrix"),
    (["gravity", "ir6", "--format", "table", "--q", POSE, "-o", "g.json"],
     "--format table does not match --output g.json"),
    (["wrench", "ir6", "--q", POSE, "--frame", "tool0"], "give --force and/or --moment"),
    (["gravity", "ir6", "--q", POSE, "--format", "xml"], "Invalid value for '--format'"),
    (["gravity", "ir6", "--q", POSE, "--payload-com", "0 0 1"], "need --payload MASS"),
])
def test_usage_errors_exit_2(args, fragment):
    """Missing or clashing options are click usage errors: exit 2."""
    result = error(*args)
    assert result.exit_code == 2 and fragment in result.stderr


def test_internal_error_is_one_line_and_exit_4(monkeypatch):
    """An unexpected exception: exit 4, one line pointing to --debug; --debug re-raises."""
    def broken(*args, **kwargs):
        raise ZeroDivisionError("boom")
    monkeypatch.setattr("robodyn.calc.robot.inverse_dynamics", broken)
    result = error("gravity", "ir6", "--q", POSE)
    assert result.exit_code == 4 and "Traceback" not in result.stderr
    assert result.stderr.strip() == ("Internal error: ZeroDivisionError: boom; rerun with "
                                     "--debug for a traceback (robodyn --debug gravity …)")
    for args in (["--debug", "gravity", "ir6", "--q", POSE],
                 ["gravity", "--debug", "ir6", "--q", POSE],
                 ["gravity", "ir6", "--q", POSE, "--debug"]):
        with pytest.raises(ZeroDivisionError):
            CliRunner().invoke(cli, args, catch_exceptions=False)


@pytest.mark.parametrize("command", ["inverse", "forward", "gravity", "wrench", "check",
                                     "fix", "joints", "report", "simulate"])
def test_every_command_takes_debug_after_its_name(command, monkeypatch):
    """`robodyn COMMAND --debug …` is accepted by every command and turns debug on."""
    import click

    seen = {}
    original = click.Context.invoke

    def spy(self, callback, *args, **kwargs):
        if self.command.name == command:
            seen["debug"] = (self.obj or {}).get("debug")
            raise click.exceptions.Exit(0)
        return original(self, callback, *args, **kwargs)
    monkeypatch.setattr(click.Context, "invoke", spy)
    required = {"wrench": ["--frame", "tip"], "report": ["-o", "r.html"]}.get(command, [])
    result = CliRunner().invoke(cli, [command, "--debug", "pendulum", *required],
                                prog_name="robodyn")
    assert "No such option" not in result.output and seen == {"debug": True}
    assert "--debug" in CliRunner().invoke(cli, [command, "--help"]).output


# ------------------------------------------------------------------ the program itself

@pytest.mark.parametrize("command", ["inverse", "forward", "gravity", "wrench", "check",
                                     "simulate"])
def test_every_help_ends_with_a_runnable_example(command):
    """Each command's --help ends with an example that runs and exits 0."""
    import shlex

    text = run(command, "--help").stdout
    example = text.split("Example")[-1].split("Options:")[0]
    lines = [line.strip() for line in example.replace("\\\n", " ").splitlines()
             if line.strip().startswith("robodyn")]
    assert lines
    for line in lines:
        run(*shlex.split(line)[1:])


def test_help_imports_no_heavy_module():
    """`robodyn --help` loads none of yourdfpy, pint, rich, pyarrow, trimesh, scipy or
    matplotlib (nor numpy: tests/cli/test_help.py)."""
    code = ("import sys; from robodyn.cli import cli\n"
            "try:\n    cli(['--help'])\nexcept SystemExit:\n    pass\n"
            "heavy = {'yourdfpy', 'pint', 'rich', 'pyarrow', 'trimesh', 'scipy',"
            " 'matplotlib'}\n"
            "print(sorted(heavy & {m.split('.')[0] for m in sys.modules}))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip().splitlines()[-1] == "[]"


# The console script's run, with what it imported printed as its process ends (an exit
# handler, which runs before the interpreter's teardown frees the modules).
AT_EXIT = ("import atexit, sys; from robodyn.cli import main\n"
           "atexit.register(lambda: print({}))\n")


@pytest.mark.parametrize("fmt", ["json", "table"])
def test_one_off_calculation_imports_nothing_heavy(fmt):
    """A plain-SI gravity run imports none of yourdfpy, trimesh, scipy, pint, rich, pyarrow."""
    code = (AT_EXIT.format("sorted({'yourdfpy', 'trimesh', 'scipy', 'pint', 'rich', "
                           "'pyarrow', 'matplotlib'} & {m.split('.')[0] for m in sys.modules})")
            + f"sys.argv = ['robodyn', 'gravity', 'ir6', '--q', '0 0 0 0 0 0', "
            f"'--format', '{fmt}']\nmain()")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    assert out.strip().splitlines()[-1] == "[]"


def test_python_dash_m_runs_the_cli():
    """`python -m robodyn` is the same program."""
    result = subprocess.run([sys.executable, "-m", "robodyn", "gravity", str(sample("pendulum")),
                             "--q", "0", "--format", "json"], capture_output=True, text=True)
    assert result.returncode == 0 and json.loads(result.stdout)["tau"] == [0.0]


def test_commands_are_registered_where_the_group_looks_for_them():
    """Every module the group imports on demand defines exactly the commands it lists."""
    import importlib

    import click

    from robodyn.cli import COMMANDS, cli

    for module in set(COMMANDS.values()):
        importlib.import_module(f"robodyn.cli.{module}")
    assert set(cli.commands) == set(COMMANDS)
    assert cli.list_commands(click.Context(cli)) == sorted(COMMANDS)


def modules_at_exit(args: list[str]) -> set[str]:
    """The modules a fresh `robodyn ARGS` process has loaded when it exits."""
    code = (AT_EXIT.format("' '.join(sorted(sys.modules))")
            + f"sys.argv = ['robodyn', *{args!r}]\nmain()")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True).stdout
    return set(out.strip().splitlines()[-1].split())


@pytest.mark.parametrize("fmt", ["table", "json"])
def test_one_off_calculation_imports_only_its_own_path(fmt):
    """`gravity` on a plain URDF loads no other command, no floating base, contacts,
    wrench, TOML, JSON (unless it writes JSON) or completion machinery, no xacro child
    process, no end-effector search, shutil (piped: no terminal to measure) or Unicode
    tables (each costs start-up time; see benchmarks/startup.py); dataclasses may load:
    the options and records are frozen dataclasses (only the calculation's: check's
    settings are created by check and report alone)."""
    loaded = modules_at_exit(["gravity", "ir6", "--q", "0 0 0 0 0 0", "--format", fmt])
    unwanted = {"robodyn.cli.check", "robodyn.cli.report", "robodyn.cli.simulate",
                "robodyn.cli.fix", "robodyn.dynamics.contacts", "robodyn.dynamics.base",
                "robodyn.dynamics.wrench", "robodyn.dynamics.forward", "robodyn.values.rotors",
                "robodyn.description.stance", "click.shell_completion", "tomllib", "tempfile",
                "subprocess", "hashlib", "json", "robodyn.description.xacro.expansion",
                "robodyn.description.end_effector", "robodyn.calc.check_settings",
                "robodyn.calc.run_options", "shutil", "unicodedata",
                } - ({"json"} if fmt == "json" else set())
    assert loaded & unwanted == set()


def test_a_table_run_loads_no_bag_reader_and_no_masked_arrays(tmp_path):
    """`inverse --trajectory` of a CSV table writing a CSV: no bag machinery (lz4, the CDR
    codec, rosbags) and no numpy.ma (pyarrow's `pa.array` imports it; the writer hands
    pyarrow its buffers instead); benchmarks/trajectory.py's 1,000-row case."""
    run = tmp_path / "run.csv"
    run.write_text("t,q_shoulder_pan\n0,0\n0.01,0.01\n0.02,0.03\n0.03,0.06\n")
    loaded = modules_at_exit(["inverse", "ir6", "--trajectory", str(run), "--output",
                              str(tmp_path / "tau.csv"), "--format", "json"])
    assert "robodyn.runs.tables" in loaded and "pyarrow" in loaded  # it did read the run
    unwanted = {"robodyn.runs.bags", "robodyn.runs.bag_inflate", "lz4", "rosbags",
                "robodyn.runs.joint_state_codec", "numpy.ma"}
    assert loaded & unwanted == set()
    assert (tmp_path / "tau.csv").read_text().startswith('"t","tau_shoulder_pan"')


def console(code: str, cwd) -> subprocess.CompletedProcess:
    """Run `code` in a fresh interpreter, as the console script would."""
    return subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          cwd=cwd, timeout=120)


@pytest.mark.parametrize(("args", "status"), [
    (["gravity", "pendulum", "--q", "0.5"], 0), (["gravity", "pendulum"], 2),
    (["gravity", "pendulum", "--q", "0 1"], 3), (["check", "bad.urdf"], 1),
])
def test_the_console_entry_keeps_exit_codes_and_every_byte(args, status, tmp_path,
                                                            monkeypatch):
    """main() ends the process with Python's own exit: the exit code and the whole output
    are the command's."""
    (tmp_path / "bad.urdf").write_text(sample("pendulum").read_text().replace(
        'ixx="0.001"', 'ixx="-0.001"'))
    monkeypatch.chdir(tmp_path)
    code = (f"import sys; from robodyn.cli import main; sys.argv = ['robodyn', *{args!r}]\n"
            "main()")
    result = console(code, tmp_path)
    assert result.returncode == status, result.stderr
    in_process = CliRunner().invoke(cli, args, prog_name="robodyn")
    assert (result.stdout, result.stderr) == (in_process.stdout, in_process.stderr)


def test_the_console_entry_flushes_a_large_output_completely(tmp_path):
    """A large JSON report through the console entry arrives whole: a 600-link chain whose
    every inertia breaks the triangle inequality, ~300 kB of findings, several times a
    pipe's buffer (the whole corpus's check is checks/test_corpus.py's)."""
    links = "".join(f'<link name="l{i}"><inertial><mass value="1"/><inertia ixx="1" '
                    'iyy="0.1" izz="0.1" ixy="0" ixz="0" iyz="0"/></inertial></link>'
                    for i in range(600))
    joints = "".join(f'<joint name="j{i}" type="revolute"><parent link="'
                     f'{"base" if i == 0 else f"l{i - 1}"}"/><child link="l{i}"/>'
                     '<origin xyz="0 0 0.1"/><axis xyz="0 0 1"/><limit effort="10" '
                     'velocity="1" lower="-1" upper="1"/></joint>' for i in range(600))
    urdf = tmp_path / "long.urdf"
    urdf.write_text(f'<robot name="long"><link name="base"/>{links}{joints}</robot>')
    code = ("import sys; from robodyn.cli import main\n"
            f"sys.argv = ['robodyn', 'check', {str(urdf)!r}, '--format', 'json',"
            " '--fail-on', 'never', '--select', 'U,I']\nmain()")
    result = console(code, tmp_path)
    assert result.returncode == 0 and len(result.stdout) > 3 * 65536
    findings = json.loads(result.stdout)["findings"]
    assert len(findings) >= 600
    assert {f"l{i}" for i in range(600)} <= {f["subject"] for f in findings}


def test_gravity_shows_each_joints_effort_limit_and_the_share_holding_takes(tmp_path):
    """gravity: effort_limit and effort_ratio = |τ|/limit per joint in JSON (null where the
    URDF gives no limit), the same columns in the table, CSV and Markdown; the pendulum's
    closed form m g l sin q against its effort="10"."""
    q = 0.7
    tau = MB * G * LB * np.sin(q)
    data = run_json("gravity", "pendulum", "--q", str(q))
    assert data["effort_limit"] == [10.0] and data["units"]["effort_limit"] == ["N*m"]
    assert data["effort_ratio"][0] == pytest.approx(abs(tau) / 10.0, rel=1e-9)
    text = sample("pendulum").read_text().replace('type="revolute"', 'type="continuous"')
    text = re.sub(r"<limit [^>]*/>", "", text)
    assert "<limit" not in text
    unlimited = tmp_path / "unlimited.urdf"
    unlimited.write_text(text)
    data = run_json("gravity", str(unlimited), "--q", str(q))
    assert data["effort_limit"] == [None] and data["effort_ratio"] == [None]
    assert data["tau"][0] == pytest.approx(tau, rel=1e-9)
    table = run("gravity", "pendulum", "--q", str(q)).stdout
    assert "limit [N·m]" in table and "τ/limit" in table
    csv = run("gravity", "pendulum", "--q", str(q), "--format", "csv").stdout
    header = next(line for line in csv.splitlines() if line.startswith("joint,"))
    assert header.startswith("joint,tau,effort_limit,effort_ratio")
    markdown = run("gravity", "pendulum", "--q", str(q), "--format", "md").stdout
    assert "| limit [N·m] | τ/limit |" in markdown


def test_a_subnormal_effort_limit_is_shown_as_given_and_its_ratio_infinite(tmp_path):
    """effort="1e-320": no numpy warning, the limit printed as 1e-320 (not 0 as noise), the
    ratio ∞ (null in JSON), τ = m g l sin q of the pendulum's 1 kg at 0.5 m."""
    import warnings

    urdf = tmp_path / "weak.urdf"
    urdf.write_text(sample("pendulum").read_text().replace('effort="10"', 'effort="1e-320"'))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        data = run_json("gravity", str(urdf), "--q", "0.3")
        text = run("gravity", str(urdf), "--q", "0.3").stdout
    assert abs(data["tau"][0]) == pytest.approx(1.0 * G * 0.5 * np.sin(0.3), rel=1e-12)
    assert data["effort_limit"] == [1e-320] and data["effort_ratio"] == [None]
    row = next(line for line in text.splitlines() if "pivot" in line)
    assert re.search(r"1e-320\s*│\s*∞", row), row


def test_wrench_of_a_floating_robot_holds_its_base_at_the_base_pose():
    """`wrench --base floating --base-pose …` (every calculation command takes them,
    DESIGN.md): τ = Jᵀ F over the joints' columns of Pinocchio's own free-flyer Jacobian of
    the quadruped's URDF at that base pose, world-aligned; a different pose, different τ;
    the JSON names the floating base."""
    import pinocchio as pin

    joints = "FL_hip=0.3, FL_knee=-0.8"
    force = [2.0, -1.0, -10.0]
    model = pin.buildModelFromUrdf(str(sample("quadruped")), pin.JointModelFreeFlyer())
    data = model.createData()
    answers = []
    for pose in ([0.0, 0.0, 0.3, 0.0, 0.0, 0.0], [0.1, 0.0, 0.3, 0.2, 0.4, 0.5]):
        out = run_json("wrench", "quadruped", "--base", "floating", "--base-pose",
                       " ".join(map(str, pose)), "--q", joints, "--frame", "FL_foot",
                       "--force", " ".join(map(str, force)))
        configuration = pin.neutral(model)
        configuration[:7] = pin.SE3ToXYZQUAT(pin.SE3(pin.rpy.rpyToMatrix(*pose[3:]),
                                                     np.array(pose[:3])))
        for name, value in (("FL_hip", 0.3), ("FL_knee", -0.8)):
            configuration[model.joints[model.getJointId(name)].idx_q] = value
        jacobian = pin.computeFrameJacobian(model, data, configuration,
                                            model.getFrameId("FL_foot"), pin.LOCAL_WORLD_ALIGNED)
        columns = [model.joints[model.getJointId(name)].idx_v for name in out["joints"]]
        expected = jacobian[:3, columns].T @ np.array(force)
        np.testing.assert_allclose(out["tau"], expected, rtol=1e-12, atol=1e-12)
        assert out["inputs"]["base"]["type"] == "floating"
        answers.append(out["tau"])
    assert not np.allclose(answers[0], answers[1])  # the pose matters
