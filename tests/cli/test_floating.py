"""The floating base and contacts on the command line: options, JSON, the table, hints."""

from __future__ import annotations

import json

import pytest
from click.testing import CliRunner

from robodyn.cli import cli

from support import DATA, corpus_dir, corpus_urdf

SOLO = "solo_description/robots/solo12.urdf"
FEET = ["--contact", "FL_FOOT", "--contact", "FR_FOOT", "--contact", "HL_FOOT",
        "--contact", "HR_FOOT"]
STANCE = ["--srdf", str(corpus_dir() / "solo_description/srdf/solo.srdf"), "--stance",
          "standing"]


def run(*args: str, code: int = 0):
    result = CliRunner().invoke(cli, list(args))
    assert result.exit_code == code, (result.stdout, result.stderr)
    return result


def test_json_has_base_contacts_and_total_mass():
    """The contract's keys: base {frame, wrench}, contacts [{frame, force, friction_ratio}]."""
    data = json.loads(run("gravity", str(corpus_urdf(SOLO)), "--base", "floating", *STANCE,
                          *FEET, "--format", "json").stdout)
    assert data["base"]["frame"] == "base_link" and len(data["base"]["wrench"]) == 6
    assert [c["frame"] for c in data["contacts"]] == ["FL_FOOT", "FR_FOOT", "HL_FOOT",
                                                      "HR_FOOT"]
    assert all(set(c) >= {"force", "friction_ratio", "normal_force"} for c in data["contacts"])
    assert data["total_mass"] == pytest.approx(2.5, rel=1e-5) and data["held"] is True
    assert data["inputs"]["base"]["pose"][2] == pytest.approx(0.235)
    assert data["inputs"]["contacts"] == ["FL_FOOT:point", "FR_FOOT:point", "HL_FOOT:point",
                                          "HR_FOOT:point"]


def test_6d_contacts_give_moments():
    """A sole as a 6d contact carries a moment too, and its centre of pressure is given."""
    path = corpus_urdf("talos_data/robots/talos_reduced.urdf")
    data = json.loads(run("gravity", str(path), "--base", "floating", "--srdf",
                          str(corpus_dir() / "talos_data/srdf/talos.srdf"), "--contact",
                          "left_sole_link:6d", "--contact", "right_sole_link:6d",
                          "--format", "json").stdout)
    assert all(len(c["moment"]) == 3 and len(c["cop"]) == 2 for c in data["contacts"])


def test_table_gives_the_base_and_contacts_with_units():
    """The table shows the base wrench and each contact's force with units."""
    out = run("gravity", str(corpus_urdf(SOLO)), "--base", "floating", *STANCE, *FEET).stdout
    assert "the environment must apply force 0 0 0 N, moment 0 0 0 N·m" in out
    assert "contact FL_FOOT (point): force 0 0 6.13126 N" in out
    assert "total mass: 2.5 kg" in out


def test_a_legged_robot_on_a_fixed_base_says_so():
    """Without --base, a legged robot is computed fixed, with a warning naming the choice."""
    result = run("gravity", str(corpus_urdf(SOLO)), "--q", "FL_KFE=-60 deg")
    assert "looks legged" in result.stderr and "--base floating --contact FL_FOOT" in (
        result.stderr)


def test_an_arm_gets_no_legged_hint():
    """A fixed arm is not told to float."""
    assert "looks legged" not in run("gravity", "ir6", "--q", "0 0 0 0 0 0").stderr


@pytest.mark.parametrize("args", [
    ["gravity", "ir6", "--q", "0 0 0 0 0 0", "--base-pose", "0 0 1 0 0 0"],
    ["gravity", "ir6", "--q", "0 0 0 0 0 0", "--contact", "tool0"],
    ["simulate", "ir6", "--q0", "0 0 0 0 0 0", "--duration", "0.01", "--contact", "tool0"],
    ["inverse", "pendulum", "--trajectory",
     str(DATA / "swing.csv"), "--contact", "bob"],
])
def test_base_options_without_a_floating_base_are_usage_errors(args):
    """--base-pose or --contact on a fixed base clash with it: exit 2, one line."""
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 2, result.stderr
    assert "needs a floating base" in result.stderr and "--base floating" in result.stderr
    assert len(result.stderr.strip().splitlines()) == 1


@pytest.mark.parametrize("args, fragment", [
    (["gravity", str(corpus_urdf(SOLO)), "--base", "floating", "--q", "FL_KFE=0", "--contact",
      "FL_FOT"], "did you mean 'FL_FOOT'"),
    (["gravity", str(corpus_urdf(SOLO)), "--base", "floating", "--q", "FL_KFE=0",
      "--contact", "FL_FOOT:flat"], "neither point nor 6d"),
    (["gravity", str(corpus_urdf(SOLO)), "--base", "floating", "--q", "FL_KFE=0",
      "--base-pose", "0 0 1 0 0"], "expected 6 values"),
    (["gravity", str(corpus_urdf(SOLO)), "--base", "floating", "--q", "FL_KFE=0",
      "--base-pose", "0 0 1 kg 0 0 0"], "is not a length"),
])
def test_bad_base_and_contact_inputs_are_one_line_errors(args, fragment):
    """Misused or mistyped base and contact options: exit 3 with the reason."""
    result = CliRunner().invoke(cli, args)
    assert result.exit_code == 3 and fragment in result.stderr, result.stderr


def test_base_pose_takes_units():
    """--base-pose "x y z roll pitch yaw" with mm and deg: the same as SI."""
    path = str(corpus_urdf(SOLO))
    a = json.loads(run("gravity", path, "--base", "floating", "--q", "FL_KFE=-1", "--base-pose",
                       "0 0 235 mm 0 0 90 deg", "--format", "json").stdout)
    b = json.loads(run("gravity", path, "--base", "floating", "--q", "FL_KFE=-1", "--base-pose",
                       "0 0 0.235 0 0 1.5707963267948966", "--format", "json").stdout)
    assert a["base"]["wrench"] == pytest.approx(b["base"]["wrench"], abs=1e-12)
