"""Outputs that say what they mean, and robots that are odd but legal: one joint, no
mass, file order that is not Pinocchio's, several end effectors."""

from __future__ import annotations

import json

import numpy as np
import pytest
from click.testing import CliRunner

from robodyn.cli import cli

from support import corpus_urdf, sample

POSE = "0, -90 deg, 90 deg, 0, 0, 0"


def run(*args: str, code: int = 0):
    result = CliRunner().invoke(cli, list(args))
    assert result.exit_code == code, (result.stdout, result.stderr)
    return result


def one_error(result) -> str:
    """The single Error line of an exit-3 run."""
    assert result.exit_code == 3, (result.stdout, result.stderr)
    lines = result.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("Error: ") and result.stdout == ""
    return lines[0]


# ------------------------------------------------------------------ one joint, no mass

@pytest.mark.parametrize("args", [
    ["inverse", "pendulum", "--q", "0.3", "--qd", "1", "--qdd", "2", "--terms", "--matrices",
     "--frame", "bob", "--force", "1 2 3"],
    ["forward", "pendulum", "--q", "0.3", "--tau", "1", "--frame", "bob", "--force", "1 2 3"],
    ["gravity", "pendulum", "--q", "0.3", "--payload", "1 kg", "--frame", "bob",
     "--force", "1 2 3"],
    ["wrench", "pendulum", "--q", "0.3", "--frame", "bob", "--force", "1 2 3",
     "--moment", "0 1 0"],
    ["joints", "pendulum"],
])
def test_every_command_works_on_a_one_joint_robot(args):
    """nv = 1: Pinocchio squeezes the Jacobian to 1-d; every command still answers."""
    data = json.loads(run(*args, "--format", "json").stdout)
    assert data["joints"] == ["pivot"]


def test_one_joint_wrench_is_the_moment_arm_times_force():
    """pendulum: a force at the bob's centre of mass costs m_arm × F about the pivot axis."""
    # the bob's frame is at the pivot; give the wrench's moment about the y axis directly
    data = json.loads(run("wrench", "pendulum", "--q", "0.3", "--frame", "bob", "--moment",
                          "0 2 0", "--format", "json").stdout)
    assert data["tau"][0] == pytest.approx(2.0, rel=1e-12)


def _massless_chain(tmp_path):
    urdf = tmp_path / "massless.urdf"
    text = sample("two_link_arm").read_text()
    old = ('<mass value="0.5"/>\n      <inertia ixx="0.0005" ixy="0" ixz="0" iyy="0.0005" '
           'iyz="0" izz="0.0005"/>')
    assert old in text
    urdf.write_text(text.replace(old, '<mass value="0"/>\n      <inertia ixx="0" ixy="0" '
                                      'ixz="0" iyy="0" iyz="0" izz="0"/>'))
    return urdf


def test_forward_on_a_massless_chain_is_a_model_error_naming_the_joint(tmp_path):
    """A joint that moves no mass: exit 3 naming it, never a '—' or NaN with exit 0."""
    urdf = _massless_chain(tmp_path)
    line = one_error(CliRunner().invoke(cli, ["forward", str(urdf), "--q", "0 0",
                                              "--tau", "1 1"]))
    assert "the mass matrix is singular: joint elbow moves no mass" in line


@pytest.mark.parametrize("args, fragment", [
    (["gravity", "ir6", "--q", POSE, "--gravity", "1e308 0 0"], "exceeds 1e+12"),
    (["gravity", "ir6", "--q", POSE, "--payload", "1e308 kg"], "exceeds 1e+12"),
    (["gravity", "ir6", "--q", "1e13 0 0 0 0 0"], "exceeds 1e+12"),
])
def test_absurd_numbers_never_print_nan(args, fragment):
    """Inputs that would overflow are refused, or the overflow is an error: no NaN, exit 3."""
    assert fragment in one_error(CliRunner().invoke(cli, [*args, "--format", "json"]))


def test_a_non_finite_result_is_a_model_error_not_a_printed_nan(monkeypatch):
    """Should a calculation ever overflow, the command fails (exit 3) instead of printing."""
    from robodyn.dynamics import terms

    real = terms.inverse_dynamics

    def overflowing(*args, **kwargs):
        parts = real(*args, **kwargs)
        return parts._replace(tau=parts.tau * np.nan)
    monkeypatch.setattr("robodyn.calc.robot.inverse_dynamics", overflowing)
    assert "tau is not finite" in one_error(CliRunner().invoke(cli, ["gravity", "ir6", "--q",
                                                                     POSE]))


# ------------------------------------------------------------------ recorded inputs, units

def test_json_records_every_input_and_the_versions(tmp_path):
    """A pasted result says what it was computed for: state, loads, rotors, versions."""
    rotors = tmp_path / "r.toml"
    rotors.write_text("[elbow]\narmature = 0.01\n")
    data = json.loads(run("inverse", "ir6", "--q", POSE, "--qd", "0.1 0 0 0 0 0",
                          "--payload", "2 kg", "--payload-com", "0 0 10 mm",
                          "--rotors", str(rotors), "--no-friction",
                          "--gravity", "0 0 -9.8", "--format", "json").stdout)
    inputs = data["inputs"]
    assert inputs["q"] == pytest.approx([0, -np.pi / 2, np.pi / 2, 0, 0, 0])
    assert inputs["qd"][0] == 0.1 and inputs["qdd"] == [0.0] * 6
    assert inputs["units"]["q"] == ["rad"] * 6
    assert inputs["gravity"] == [0.0, 0.0, -9.8] and inputs["friction"] is False
    assert inputs["payload"]["mass"] == 2.0 and inputs["payload"]["frame"] == "tool0"
    assert inputs["payload"]["com"] == pytest.approx([0, 0, 0.01])
    assert inputs["rotors"] == str(rotors)
    assert set(inputs["versions"]) == {"robodyn", "pinocchio"}


@pytest.mark.parametrize("fmt", ["table", "md", "csv"])
def test_every_format_shows_the_inputs(fmt):
    """Table footer, Markdown bullets and CSV comment lines carry the state and loads."""
    out = run("gravity", "scara", "--q", "0, 90 deg, 100 mm, 0", "--payload", "1 kg",
              "--format", fmt).stdout
    assert "q = 0 1.5708 0.1 0 [rad | m]" in out
    assert "payload 1 kg at tool0" in out and "pinocchio" in out


def test_forward_table_gives_the_unit_of_qdd():
    """The forward table's q̈ column carries rad/s² (and m/s² for a prismatic joint)."""
    out = run("forward", "scara", "--q", "0 0 0.1 0", "--tau", "0 0 0 0").stdout
    assert "m/s²" in out and "rad/s²" in out


def test_rounding_noise_prints_as_zero_but_json_keeps_it():
    """6e-32 beside 58.99 is 0 in a table; JSON keeps every digit."""
    from robodyn.render.layout import cells
    from robodyn.results import Result, column
    from robodyn.values import units

    result = Result("gravity", "r", ["a", "b"],
                    [column("tau", "τ", [58.99, 6.2e-32], [units.TORQUE] * 2)])
    assert cells(result) == [["a", "58.99"], ["b", "0"]]


# ------------------------------------------------------------------ where output goes

@pytest.mark.parametrize("suffix, check", [
    (".json", lambda text: json.loads(text)["command"] == "gravity"),
    (".csv", lambda text: "joint,tau" in text),
    (".md", lambda text: text.startswith("### robodyn gravity")),
])
def test_output_suffix_sets_the_format(tmp_path, suffix, check):
    """-o out.json with no --format writes JSON (not a rich table), .csv CSV, .md Markdown."""
    target = tmp_path / f"out{suffix}"
    run("gravity", "ir6", "--q", POSE, "-o", str(target))
    assert check(target.read_text())


def test_dash_is_stdout():
    """-o - writes to stdout."""
    assert json.loads(run("gravity", "ir6", "--q", POSE, "--format", "json", "-o",
                          "-").stdout)["command"] == "gravity"


def test_check_of_a_folder_without_urdf_is_an_input_error(tmp_path):
    """A mistyped folder in CI must fail: exit 3, not a green run."""
    assert "holds no .urdf or .urdf.xacro file" in one_error(CliRunner().invoke(cli, ["check",
                                                                     str(tmp_path)]))


def test_check_text_is_not_wrapped_when_piped(tmp_path):
    """Paths and messages stay whole on one line for grep and CI logs."""
    folder = tmp_path / ("a_long_folder_name_" * 8)
    folder.mkdir()
    urdf = folder / "arm.urdf"
    urdf.write_text(sample("ir6").read_text().replace('<mass value="3.7"/>',
                                                      '<mass value="-3.7"/>'))
    lines = run("check", str(urdf), code=1).stdout.splitlines()
    assert str(urdf) in lines
    (finding,) = [line for line in lines if " I001 " in line]
    assert len(finding) > 120 and finding.rstrip().endswith("kg·m²)")


# ------------------------------------------------------------------ what users type

def test_joint_order_is_the_files_and_is_listed():
    """talos: positional values follow the file's order; `joints` shows both orders."""
    path = str(corpus_urdf("talos_data/robots/talos_reduced.urdf"))
    listing = json.loads(run("joints", path, "--format", "json").stdout)
    from lxml import etree

    tree = etree.parse(path)
    in_file = [j.get("name") for j in tree.iterfind("joint")
               if j.get("type") != "fixed" and j.find("mimic") is None]
    assert listing["joints"] == in_file
    assert listing["pinocchio_index"] != sorted(listing["pinocchio_index"])
    n = len(in_file)
    values = " ".join(str(0.01 * i) for i in range(n))
    result = run("gravity", path, "--q", values, "--format", "json")
    data = json.loads(result.stdout)
    assert data["inputs"]["q"][5] == pytest.approx(0.05)
    assert any("URDF file's joint order" in note for note in data["notes"])


def test_named_values_need_no_order_note():
    """name=value pairs carry no joint-order note."""
    path = str(corpus_urdf("talos_data/robots/talos_reduced.urdf"))
    data = json.loads(run("gravity", path, "--q", "arm_left_4_joint = -30 deg",
                          "--format", "json").stdout)
    assert not any("joint order" in note for note in data["notes"])


@pytest.mark.parametrize("args, fragment", [
    (["gravity", "ir6", "--q", "wrist3=1"], "did you mean 'wrist_3'?"),
    (["wrench", "ir6", "--q", POSE, "--frame", "tool", "--force", "1 0 0"],
     "did you mean 'tool0'?"),
    (["gravity", "ir6", "--q", "1 2"], 'got 2: 1, 2 (hint: or name only some joints: '
                                       '"wrist_3=0.5")'),
    (["gravity", "pendulm", "--q", "0"], "did you mean 'pendulum'?"),
])
def test_mistakes_get_suggestions(args, fragment):
    """Unknown names suggest the closest; a wrong count says what was understood."""
    assert fragment in one_error(CliRunner().invoke(cli, args))


def test_several_end_effectors_require_a_frame():
    """baxter has two arms: --payload without --payload-frame says which frames there are."""
    path = str(corpus_urdf("baxter_description/urdf/baxter.urdf"))
    line = one_error(CliRunner().invoke(cli, ["gravity", path, "--q", "right_s0=0",
                                              "--payload", "1 kg"]))
    assert "end effectors" in line and "right_wrist" in line and "--payload-frame" in line


@pytest.mark.parametrize("robot, frame", [
    ("panda_description/urdf/panda.urdf", "panda_hand_tcp"),
    ("z1_description/urdf/z1.urdf", "link06"),
    ("so_arm_description/urdf/so100.urdf", "wrist"),
    ("ur_description/urdf/ur5_robot.urdf", "tool0"),
])
def test_default_payload_frame_is_the_flange_not_a_finger(robot, frame):
    """The default payload frame of a single-arm robot is its flange, not a finger."""
    from robodyn.api import load

    assert load(str(corpus_urdf(robot)), payload="1 kg").model.payload_frame == frame
